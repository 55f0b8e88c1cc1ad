#include "cedplan/analysis/flow_bounds.hpp"

#include <algorithm>
#include <limits>

#include "analysis/angle_law_bounds.hpp"
#include "analysis/half_edge_bounds.hpp"
#include "analysis/lp_bounds.hpp"

namespace cedplan {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// -x without producing -0.0 (a lower bound of "-0" would read oddly in the JSON output).
double negated(double x) { return -x + 0.0; }

bool atMostLimit(double upper, double pmax) { return upper <= pmax + kSatisficingTolerance; }

bool withinLimit(double upper, double lower, double pmax) {
  return atMostLimit(upper, pmax) && atMostLimit(-lower, pmax);
}
}  // namespace

FlowBoundEvaluator::FlowBoundEvaluator(const Network& network, BoundOptions options, Progress stop)
    : network_(&network), options_(options), stop_(stop), buffers_(std::make_unique<HalfEdgeBuffers>()) {
  if (options_.method == BoundMethod::Lp) lp_ = std::make_unique<LpBoundsEngine>(network, options_.capacity_rows);
  if (options_.method == BoundMethod::Kvl) kvl_ = std::make_unique<AngleLawBoundsEngine>(network, options_.capacity_rows, options_.threads);
}
FlowBoundEvaluator::~FlowBoundEvaluator() = default;
FlowBoundEvaluator::FlowBoundEvaluator(FlowBoundEvaluator&&) noexcept = default;
FlowBoundEvaluator& FlowBoundEvaluator::operator=(FlowBoundEvaluator&&) noexcept = default;

void FlowBoundEvaluator::setThreads(std::size_t threads) {
  options_.threads = threads;
  if (kvl_) kvl_->setThreads(threads);
}

// Procedure 5.1, eqs. (104)-(115); Theorem 5.1 per line.
FlowBounds FlowBoundEvaluator::bounds(const KeyLineSet& key) {
  const Network& network = *network_;
  if (lp_) return lp_->bounds(key, stop_);
  if (kvl_) return kvl_->bounds(key, stop_);
  FlowBounds result;
  prepareHalfEdges(network, key, *buffers_);
  if (findKeyFreeCycle(*buffers_)) {
    result.status = BoundsStatus::UnboundedCycle;
    result.cycle = buffers_->cycle;
    result.satisficing = false;
    return result;
  }
  HalfEdgeEvaluator evaluator(options_.method, *buffers_);
  evaluator.evaluateAll();
  result.lines.resize(network.numLines());
  result.satisficing = true;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const LineIndex line{l};
    LineFlowBounds& b = result.lines[l];
    b.ub_sourcing = evaluator.value(HalfEdgeKind::Sourcing, halfEdge(line, false));
    b.ub_sinking = evaluator.value(HalfEdgeKind::Sinking, halfEdge(line, false));
    b.lb_sourcing = negated(evaluator.value(HalfEdgeKind::Sourcing, halfEdge(line, true)));
    b.lb_sinking = negated(evaluator.value(HalfEdgeKind::Sinking, halfEdge(line, true)));
    b.ub = std::min(b.ub_sourcing, b.ub_sinking);
    b.lb = std::max(b.lb_sourcing, b.lb_sinking);
    b.ok = withinLimit(b.ub, b.lb, network.line(line).pmax);
    result.satisficing = result.satisficing && b.ok;
  }
  return result;
}

// Theorem 5.1: every line within its limit. Faithful evaluates half-edges on demand and stops
// at the first failing line; the sinking value is only needed where sourcing does not suffice.
bool FlowBoundEvaluator::isSatisficing(const KeyLineSet& key) {
  const Network& network = *network_;
  if (lp_) return lp_->isSatisficing(key, *buffers_);
  if (kvl_) return kvl_->isSatisficing(key, stop_, last_stopped_);
  prepareHalfEdges(network, key, *buffers_);
  if (findKeyFreeCycle(*buffers_)) return false;
  HalfEdgeEvaluator evaluator(options_.method, *buffers_);
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const LineIndex line{l};
    const double pmax = network.line(line).pmax;
    const auto bounded_above = [&](bool reversed) {
      return atMostLimit(evaluator.value(HalfEdgeKind::Sourcing, halfEdge(line, reversed)), pmax) ||
             atMostLimit(evaluator.value(HalfEdgeKind::Sinking, halfEdge(line, reversed)), pmax);
    };
    // UB(k->m) <= pmax, and LB(k->m) >= -pmax, i.e. UB(m->k) <= pmax.
    if (!bounded_above(false) || !bounded_above(true)) return false;
  }
  return true;
}

FlowBounds boundLineFlows(const Network& network, const KeyLineSet& key, const BoundOptions& options) {
  return FlowBoundEvaluator(network, options).bounds(key);
}

bool isConstraintSatisficing(const Network& network, const KeyLineSet& key, const BoundOptions& options) {
  return FlowBoundEvaluator(network, options).isSatisficing(key);
}

// SPEC §8: UB(a->b) = ub if the line runs a->b, else -lb; LB likewise.
double directedUpper(const Network& network, const FlowBounds& bounds, LineIndex l, BusIndex tail) {
  if (l.value() >= bounds.lines.size()) return kInf;
  const LineFlowBounds& b = bounds.lines[l.value()];
  return network.line(l).from == tail ? b.ub : negated(b.lb);
}

double directedLower(const Network& network, const FlowBounds& bounds, LineIndex l, BusIndex tail) {
  if (l.value() >= bounds.lines.size()) return -kInf;
  const LineFlowBounds& b = bounds.lines[l.value()];
  return network.line(l).from == tail ? b.lb : negated(b.ub);
}

}  // namespace cedplan
