#include "analysis/angle_law_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <thread>

#include "analysis/lp_bounds.hpp"

namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Each new domain end is widened by this much of C before asin: the LP solves to 1e-10, so
// the bound it returns may sit that far inside the true optimum, and a domain must never cut a
// physical state off.
constexpr double kDomainPad = 1e-9;
// A sweep that shrinks no domain end by more than this (rad) ends the fixpoint.
constexpr double kShrinkTolerance = 1e-5;
// A remembered solution is reused while it violates the tightened model by at most this share
// of C (the LP's own tolerance): the value it gives is then at most that much looser.
constexpr double kReuseTolerance = 1e-10;
// Fixpoints remembered for later key sets (the key-free one always among them).
constexpr std::size_t kKnownSets = 16;
// At most this many sweeps (each a valid bound; measured: 3-12 reach the tolerance).
constexpr std::size_t kMaxSweeps = 40;
// In the first sweeps from the cohesive region every domain moves far, and a line's own basis
// from the last sweep is far from optimal: these sweeps start each line from the basis the
// previous line of the sweep ended on for the same sense, with the primal simplex (measured on
// case118: half the pivots). A key set started from a remembered fixpoint re-solves from its
// own bases (the dual simplex) from the first sweep.
constexpr std::size_t kPrimalSweeps = 2;
constexpr std::size_t kNoSlot = static_cast<std::size_t>(-1);

bool atMostLimit(double upper, double pmax) { return upper <= pmax + kSatisficingTolerance; }

double asinClamped(double ratio) { return std::asin(std::clamp(ratio, -1.0, 1.0)); }

// The angle interval a flow interval [lb, ub] implies on the cohesive region (sin is increasing
// on [−π/2, π/2]), padded outward.
AngleDomain domainOf(double lb, double ub, double capacity) {
  return {asinClamped(lb / capacity - kDomainPad), asinClamped(ub / capacity + kDomainPad)};
}

}  // namespace

AngleLawBoundsEngine::AngleLawBoundsEngine(const Network& network, bool capacity_rows, std::size_t threads)
    : network(network), capacity_rows(capacity_rows), threads(threads) {}

// The models of both blocks for this key set, with its starting domains, and the lines of each
// block: the cycle lines split in two halves in line order (neighbours in line order warm-start
// each other), each bridge with the block its index falls in.
void AngleLawBoundsEngine::prepare(const KeyLineSet& key) {
  const std::size_t num_lines = network.numLines();
  if (!blocks[0].relaxation) {
    FlowRelaxationOptions options;
    options.capacity_rows = capacity_rows;
    options.angle_law = true;
    for (Block& block : blocks) block.relaxation = std::make_unique<FlowRelaxation>(network, key, options);
    const FlowRelaxation& lp = *blocks[0].relaxation;
    std::vector<std::size_t> cyclic;
    for (std::size_t l = 0; l < num_lines; ++l)
      if (lp.hasAngleRow(LineIndex{l})) cyclic.push_back(l);
    const std::size_t split = cyclic.empty() ? num_lines : cyclic[cyclic.size() / 2];
    for (std::size_t l = 0; l < num_lines; ++l) blocks[l < split ? 0 : 1].lines.push_back(l);
  } else {
    for (Block& block : blocks) block.relaxation->setKeyLines(key);
  }
  // Start from the cohesive region, narrowed by the fixpoint of every remembered subset of the
  // key set: the states this key set covers are among those a subset covers (monotonicity), so
  // each such domain is valid here and the sweeps start close to the end. A key line's flow is
  // within ±pmax (premise (ii) of the theorem), so its angle is within ±asin(pmax/C) at once.
  cold_start = std::none_of(known.begin(), known.end(), [&](const Known& k) { return k.key.isSubsetOf(key); });
  for (std::size_t l = 0; l < num_lines; ++l) {
    const LineIndex line{l};
    if (!blocks[0].relaxation->hasAngleRow(line)) continue;
    AngleDomain start;
    if (key.contains(line)) {
      const double limit = asinClamped(network.line(line).pmax / network.capacity(line) + kDomainPad);
      start = {-limit, limit};
    }
    for (const Known& k : known) {
      if (!k.key.isSubsetOf(key)) continue;
      start.lower = std::max(start.lower, k.domains[l].lower);
      start.upper = std::min(start.upper, k.domains[l].upper);
    }
    for (Block& block : blocks) block.relaxation->setAngleDomain(line, start);
  }
}

void AngleLawBoundsEngine::remember(const KeyLineSet& key) {
  std::vector<AngleDomain> domains(network.numLines());
  for (std::size_t l = 0; l < network.numLines(); ++l) domains[l] = blocks[0].relaxation->angleDomain(LineIndex{l});
  const auto same = std::find_if(known.begin(), known.end(), [&](const Known& k) { return k.key == key; });
  if (same != known.end()) known.erase(same);
  if (known.size() >= kKnownSets) known.erase(known.begin() + (key.empty() ? 0 : 1));  // keep the key-free one
  known.push_back(Known{key, std::move(domains), within});
  std::stable_partition(known.begin(), known.end(), [](const Known& k) { return k.key.empty(); });
}

// One side of a line's bound, in its block's model. When the last solution of this objective
// still satisfies the (only tightened) model, it is still optimal: its value is reused.
std::optional<double> AngleLawBoundsEngine::bound(Block& block, LineIndex line, int sense) {
  FlowRelaxation& lp = *block.relaxation;
  const std::size_t slot = 2 * line.value() + (sense > 0 ? 0 : 1);
  Solved& last = solved[slot];
  if (last.valid && lp.admits(last.state, kReuseTolerance)) return last.value;
  std::vector<unsigned char>& basis = bases[slot];
  auto start = FlowRelaxation::WarmStart::Dual;
  std::size_t& previous = block.previous_slot[sense > 0 ? 0 : 1];
  if (cold_start && sweeps_ <= kPrimalSweeps) {
    start = FlowRelaxation::WarmStart::Primal;
    if (previous != kNoSlot)
      basis = bases[previous];
    else
      basis.clear();  // from the model's current basis
  }
  previous = slot;
  const std::optional<double> value = detail::solveBoundFrom(lp, network, line, sense, block.why, basis, start);
  last.valid = value.has_value() && std::isfinite(*value);
  if (last.valid) {
    last.value = *value;
    last.state = lp.angleLawState();
  }
  return value;
}

// One block's part of a sweep: Gauss-Seidel over its lines in its own model. Only this block
// touches its lines' slots, bounds and domains, so the blocks may run at the same time.
AngleLawBoundsEngine::BlockSweep AngleLawBoundsEngine::sweepBlock(Block& block, bool until_satisficing,
                                                                  const Progress& stop) {
  FlowRelaxation& lp = *block.relaxation;
  BlockSweep out;
  for (const std::size_t l : block.lines) {
    const LineIndex line{l};
    const bool cyclic = lp.hasAngleRow(line);
    // A bridge's bound does not feed the fixpoint: bounds() takes it once at the end, and the
    // satisficing test only until it is within (the model only shrinks).
    if (!cyclic && (!until_satisficing || within[l] != 0)) continue;
    if (stop.stopRequested()) return {Outcome::Stopped, false, false};
    const std::optional<double> ub = bound(block, line, +1);
    if (!ub) return {Outcome::Infeasible, false, false};
    const std::optional<double> lb = bound(block, line, -1);
    if (!lb) return {Outcome::Infeasible, false, false};
    upper[l] = std::min(upper[l], *ub);
    lower[l] = std::max(lower[l], *lb);
    const double pmax = network.line(line).pmax;
    if (atMostLimit(upper[l], pmax) && atMostLimit(-lower[l], pmax)) within[l] = 1;
    out.all_within = out.all_within && within[l] != 0;
    if (!cyclic) continue;
    const AngleDomain old = lp.angleDomain(line);
    const AngleDomain found = domainOf(lower[l], upper[l], network.capacity(line));
    const AngleDomain next{std::max(old.lower, found.lower), std::min(old.upper, found.upper)};
    if (next.lower > old.lower || next.upper < old.upper) lp.setAngleDomain(line, next);
    out.shrunk = out.shrunk || next.lower > old.lower + kShrinkTolerance || next.upper < old.upper - kShrinkTolerance;
  }
  return out;
}

// A test starts from the domains of its remembered subsets, where most lines are known within:
// the few others are bounded first, in that (valid) starting model. A set that only keys lines
// beyond their limits then passes in a handful of LPs instead of sweeps over every cycle line.
AngleLawBoundsEngine::Outcome AngleLawBoundsEngine::checkUnknown(const Progress& stop) {
  Block& block = blocks[0];
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    if (within[l] != 0) continue;
    if (stop.stopRequested()) return Outcome::Stopped;
    const LineIndex line{l};
    const std::optional<double> ub = bound(block, line, +1);
    if (!ub) return Outcome::Infeasible;
    const std::optional<double> lb = bound(block, line, -1);
    if (!lb) return Outcome::Infeasible;
    upper[l] = std::min(upper[l], *ub);
    lower[l] = std::max(lower[l], *lb);
    const double pmax = network.line(line).pmax;
    if (!atMostLimit(upper[l], pmax) || !atMostLimit(-lower[l], pmax)) return Outcome::Converged;  // the sweeps decide
    within[l] = 1;
  }
  return Outcome::Satisficing;
}

// docs/lp-method.md §5: the angle-domain fixpoint, block Jacobi over two blocks of Gauss-Seidel.
AngleLawBoundsEngine::Outcome AngleLawBoundsEngine::tighten(const KeyLineSet& key, bool until_satisficing,
                                                            const Progress& stop, std::string& why) {
  prepare(key);
  const std::size_t num_lines = network.numLines();
  upper.assign(num_lines, kInf);
  lower.assign(num_lines, -kInf);
  within.assign(num_lines, 0);
  solved.assign(2 * num_lines, Solved{});  // a new key set: no solution carries over
  bases.resize(2 * num_lines);
  for (Block& block : blocks) block.previous_slot = {kNoSlot, kNoSlot};
  for (std::size_t l = 0; l < num_lines; ++l) within[l] = key.contains(LineIndex{l}) ? 1 : 0;  // |f| <= pmax is a row
  for (const Known& k : known)
    if (k.key.isSubsetOf(key))
      for (std::size_t l = 0; l < num_lines; ++l) within[l] = within[l] != 0 || k.within[l] != 0 ? 1 : 0;
  const bool parallel = threads > 1 && !blocks[0].lines.empty() && !blocks[1].lines.empty();
  sweeps_ = 0;
  if (until_satisficing) {
    const Outcome checked = checkUnknown(stop);
    if (checked == Outcome::Infeasible) {
      why = blocks[0].why;
      return Outcome::Infeasible;
    }
    if (checked == Outcome::Stopped) return checked;
    if (checked == Outcome::Satisficing) {
      remember(key);
      return checked;
    }
  }
  while (sweeps_ < kMaxSweeps) {
    ++sweeps_;
    std::array<BlockSweep, kBlocks> swept;
    if (parallel) {
      std::exception_ptr error;
      {
        std::jthread second([&] {
          try {
            swept[1] = sweepBlock(blocks[1], until_satisficing, stop);
          } catch (...) {
            error = std::current_exception();
          }
        });
        swept[0] = sweepBlock(blocks[0], until_satisficing, stop);
      }
      if (error) std::rethrow_exception(error);
    } else {
      for (std::size_t b = 0; b < kBlocks; ++b) swept[b] = sweepBlock(blocks[b], until_satisficing, stop);
    }
    for (std::size_t b = 0; b < kBlocks; ++b)
      if (swept[b].outcome == Outcome::Infeasible) {
        why = blocks[b].why;
        return Outcome::Infeasible;
      }
    if (swept[0].outcome == Outcome::Stopped || swept[1].outcome == Outcome::Stopped) return Outcome::Stopped;
    // Each block's new domains to the other block's model.
    for (std::size_t b = 0; b < kBlocks; ++b)
      for (const std::size_t l : blocks[b].lines) {
        const LineIndex line{l};
        if (!blocks[b].relaxation->hasAngleRow(line)) continue;
        const AngleDomain d = blocks[b].relaxation->angleDomain(line);
        FlowRelaxation& other = *blocks[1 - b].relaxation;
        const AngleDomain o = other.angleDomain(line);
        if (o.lower != d.lower || o.upper != d.upper) other.setAngleDomain(line, d);
      }
    if (until_satisficing && swept[0].all_within && swept[1].all_within) {
      remember(key);
      return Outcome::Satisficing;
    }
    if (!swept[0].shrunk && !swept[1].shrunk) break;
  }
  remember(key);
  return Outcome::Converged;
}

// SPEC §5 `kvl`: the fixpoint, then the bridges' bounds in the final model.
FlowBounds AngleLawBoundsEngine::bounds(const KeyLineSet& key, const Progress& stop) {
  std::string why;
  const auto infeasible = [&] {
    FlowBounds out;
    out.status = BoundsStatus::Infeasible;
    out.message = why;
    return out;
  };
  const auto stopped = [&](std::size_t bounded) {
    FlowBounds out;
    out.status = BoundsStatus::Stopped;
    out.message = std::to_string(bounded) + " of " + std::to_string(network.numLines()) + " lines bounded";
    return out;
  };
  const Outcome outcome = tighten(key, false, stop, why);
  if (outcome == Outcome::Infeasible) return infeasible();
  if (outcome == Outcome::Stopped) return stopped(0);
  FlowRelaxation& lp = *blocks[0].relaxation;
  if (network.numLines() == 0 && !detail::feasible(lp)) {
    why = "no balanced operating point exists";
    return infeasible();
  }
  FlowBounds result;
  result.lines.resize(network.numLines());
  result.angle_domains.resize(network.numLines());
  result.sweeps = sweeps_;
  result.satisficing = true;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const LineIndex line{l};
    if (!lp.hasAngleRow(line)) {
      if (stop.stopRequested()) return stopped(l);
      const std::optional<double> ub = detail::solveBound(lp, network, line, +1, why);
      if (!ub) return infeasible();
      const std::optional<double> lb = detail::solveBound(lp, network, line, -1, why);
      if (!lb) return infeasible();
      upper[l] = *ub;
      lower[l] = *lb;
    }
    LineFlowBounds& b = result.lines[l];
    b.has_sourcing_sinking = false;
    b.ub = detail::snappedToCap(upper[l], network, key, line, capacity_rows);
    b.lb = -detail::snappedToCap(-lower[l], network, key, line, capacity_rows) + 0.0;
    b.ub_sourcing = b.ub_sinking = b.ub;
    b.lb_sourcing = b.lb_sinking = b.lb;
    const double pmax = network.line(line).pmax;
    b.ok = atMostLimit(b.ub, pmax) && atMostLimit(-b.lb, pmax);
    result.satisficing = result.satisficing && b.ok;
    result.angle_domains[l] =
        lp.hasAngleRow(line) ? lp.angleDomain(line) : domainOf(lower[l], upper[l], network.capacity(line));
  }
  return result;
}

bool AngleLawBoundsEngine::isSatisficing(const KeyLineSet& key, const Progress& stop, bool& stopped) {
  std::string why;
  stopped = false;
  // A search tests many key sets: the key-free fixpoint, once, starts every one of them.
  if (known.empty() && !key.empty()) {
    const Outcome alone = tighten(KeyLineSet(network.numLines()), false, stop, why);
    if (alone == Outcome::Infeasible) return false;
    if (alone == Outcome::Stopped) {
      known.clear();  // a later test computes it again
      stopped = true;
      return false;
    }
  }
  const Outcome outcome = tighten(key, true, stop, why);
  if (outcome == Outcome::Satisficing) return true;
  if (outcome == Outcome::Infeasible) return false;
  if (outcome == Outcome::Stopped) {
    stopped = true;
    return false;
  }
  // Converged with a line beyond its pmax (or no line at all: then a point must exist).
  if (network.numLines() == 0) return detail::feasible(*blocks[0].relaxation);
  const std::size_t num_lines = network.numLines();
  for (std::size_t l = 0; l < num_lines; ++l) {
    const LineIndex line{l};
    if (key.contains(line)) continue;
    const double pmax = network.line(line).pmax;
    if (!atMostLimit(upper[l], pmax) || !atMostLimit(-lower[l], pmax)) return false;
  }
  return true;
}

}  // namespace cedplan
