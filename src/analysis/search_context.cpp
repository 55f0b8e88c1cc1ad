#include "analysis/search_context.hpp"

#include <cmath>
#include <limits>

#include "cedplan/analysis/placement.hpp"

namespace cedplan::search {

namespace {
// Report the number of sets tested once per this many tests (a test costs microseconds).
constexpr std::uint64_t kProgressStride = 32;
}  // namespace

double wallClockLimit(const SearchOptions& options) {
  if (options.time_limit) return *options.time_limit;
  return options.search_budget ? std::numeric_limits<double>::infinity() : options.default_time_limit;
}

BoundMethod relaxationOf(BoundMethod method) {
  return method == BoundMethod::Faithful ? BoundMethod::Tightened : method;
}

bool mustHitCycles(BoundMethod method) {
  return method == BoundMethod::Faithful || method == BoundMethod::Tightened;
}

bool isDeployable(const Network& network, const KeyLineSet& key) {
  for (const LineIndex l : key.lines())
    if (deployOptions(network, key, l, PlacementPolicy::Auto).empty()) return false;
  return true;
}

LineBits placeableLines(const Network& network) {
  LineBits out(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    KeyLineSet alone(network.numLines());
    alone.insert(LineIndex{l});
    if (!deployOptions(network, alone, LineIndex{l}, PlacementPolicy::Auto).empty()) out.set(l);
  }
  return out;
}

LineBits undeployableBeside(const Network& network, const LineBits& base, const LineBits& candidates) {
  LineBits out(network.numLines());
  const KeyLineSet base_set = base.toKeySet();
  for (const std::size_t l : candidates.indices()) {
    KeyLineSet with = base_set;
    with.insert(LineIndex{l});
    if (deployOptions(network, with, LineIndex{l}, PlacementPolicy::Auto).empty()) out.set(l);
  }
  return out;
}

SetTester::SetTester(const Network& network, const SearchOptions& options, WorkerPool& pool)
    : network_(network),
      deployable_(options.deployable),
      target_is_relaxation_(relaxationOf(options.bounds.method) == options.bounds.method && !options.deployable),
      cycles_(mustHitCycles(options.bounds.method)),
      pool_(pool),
      progress_(options.progress),
      bound_threads_(options.bounds.threads),
      per_line_monotone_(relaxationOf(options.bounds.method) == BoundMethod::Lp ||
                         relaxationOf(options.bounds.method) == BoundMethod::Kvl),
      known_forced_(network.numLines()) {
  if (options.known_forced_network == &network)
    for (const LineIndex l : options.known_forced) known_forced_.set(l.value());
  BoundOptions target = options.bounds;
  if (pool.size() > 1) target.threads = 1;  // the workers already fill the cores
  BoundOptions relaxed{relaxationOf(options.bounds.method), options.bounds.capacity_rows};
  relaxed.threads = target.threads;
  // A test in flight ends at the limit plus the final proof's grace, or at an interrupt.
  Progress stop = options.progress;
  const double limit = wallClockLimit(options);
  if (std::isfinite(limit)) stop = stop.withTimeLimit(limit * (1.0 + kProofGraceShare));
  for (std::size_t w = 0; w < pool.size(); ++w) {
    target_.emplace_back(network, target, stop);
    if (relaxed.method != options.bounds.method) relaxed_.emplace_back(network, relaxed, stop);
  }
}

bool SetTester::count() {
  const std::uint64_t tested = tested_.fetch_add(1) + 1;
  if (tested % kProgressStride == 0) progress_.advance(ProgressStage::Search, tested, 0);
  return true;
}

FlowBoundEvaluator& SetTester::evaluator(std::vector<FlowBoundEvaluator>& of, std::size_t worker) {
  FlowBoundEvaluator& e = of[worker];
  if (pool_.size() > 1) e.setThreads(worker == 0 && !pool_.busy() ? bound_threads_ : 1);
  return e;
}

bool SetTester::verdict(FlowBoundEvaluator& evaluator, const LineBits& set) {
  static_cast<void>(count());  // always true: counting only
  const bool passes = evaluator.isSatisficing(set.toKeySet());
  if (evaluator.lastTestStopped()) aborted_.store(true);
  return passes;
}

bool SetTester::target(const LineBits& set, std::size_t worker) {
  if (deployable_ && !isDeployable(network_, set.toKeySet())) return false;
  return verdict(evaluator(target_, worker), set);
}

bool SetTester::relaxed(const LineBits& set, std::size_t worker) {
  return verdict(evaluator(relaxed_.empty() ? target_ : relaxed_, worker), set);
}

LineBits SetTester::failingLines(const LineBits& set, std::size_t worker) {
  FlowBoundEvaluator& evaluator = this->evaluator(relaxed_.empty() ? target_ : relaxed_, worker);
  static_cast<void>(count());  // always true: counting only
  const FlowBounds bounds = evaluator.bounds(set.toKeySet());
  LineBits out(network_.numLines());
  if (bounds.status == BoundsStatus::Stopped) aborted_.store(true);
  if (bounds.status == BoundsStatus::UnboundedCycle) {
    for (const LineIndex l : bounds.cycle)
      if (!set.test(l.value())) out.set(l.value());
    return out;
  }
  if (bounds.status != BoundsStatus::Ok) return out;
  for (std::size_t l = 0; l < bounds.lines.size(); ++l)
    if (!bounds.lines[l].ok && !set.test(l)) out.set(l);
  return out;
}

const LineBits& SetTester::forcedCandidates() {
  if (!forced_candidates_) {
    const std::size_t num_lines = network_.numLines();
    forced_candidates_ = per_line_monotone_ ? failingLines(known_forced_, 0) : LineBits::all(num_lines);
  }
  return *forced_candidates_;
}

std::vector<char> SetTester::targetBatch(const std::vector<LineBits>& sets) {
  std::vector<char> out(sets.size(), 0);
  pool_.run(sets.size(), [&](std::size_t i, std::size_t w) { out[i] = target(sets[i], w) ? 1 : 0; });
  return out;
}

std::vector<char> SetTester::relaxedBatch(const std::vector<LineBits>& sets) {
  std::vector<char> out(sets.size(), 0);
  pool_.run(sets.size(), [&](std::size_t i, std::size_t w) { out[i] = relaxed(sets[i], w) ? 1 : 0; });
  return out;
}

}  // namespace cedplan::search
