#include "analysis/lp_bounds.hpp"

#include <cmath>
#include <optional>
#include <limits>
#include <string>


namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative distance within which a bound is read as the line's own limit: covers the
// rounding of a basic solution (~1e-12), far below kSatisficingTolerance, so snapping never
// changes a verdict.
constexpr double kLpSnapTolerance = 1e-11;

// -x without producing -0.0 (as in flow_bounds.cpp).
double negated(double x) { return -x + 0.0; }

bool atMostLimit(double upper, double pmax) { return upper <= pmax + kSatisficingTolerance; }

}  // namespace

namespace detail {

namespace {
std::optional<double> boundOf(const RelaxationOptimum& optimum, const FlowRelaxation& relaxation,
                              const Network& network, LineIndex line, int sense, std::string& why) {
  switch (optimum.status) {
    case LpStatus::Optimal: return relaxation.flows()[line.value()];
    case LpStatus::Unbounded: return sense > 0 ? kInf : -kInf;
    case LpStatus::Infeasible: why = optimum.message; return std::nullopt;
    case LpStatus::Failed: break;
  }
  throw LpSolveError(std::string("LP bound of line ") + network.line(line).id + " (" +
                     (sense > 0 ? "max" : "min") + " flow): " + optimum.message);
}
}  // namespace

std::optional<double> solveBoundFrom(FlowRelaxation& relaxation, const Network& network, LineIndex line, int sense,
                                     std::string& why, std::vector<unsigned char>& basis,
                                     FlowRelaxation::WarmStart start) {
  const RelaxationTerm term{RelaxationTerm::Column::Flow, line.value(), 1.0};
  return boundOf(relaxation.optimizeFrom(std::span<const RelaxationTerm>(&term, 1), sense, basis, start), relaxation,
                 network, line, sense, why);
}

std::optional<double> solveBound(FlowRelaxation& relaxation, const Network& network, LineIndex line, int sense,
                                 std::string& why) {
  const RelaxationTerm term{RelaxationTerm::Column::Flow, line.value(), 1.0};
  return boundOf(relaxation.optimize(std::span<const RelaxationTerm>(&term, 1), sense), relaxation, network, line,
                 sense, why);
}

bool feasible(FlowRelaxation& relaxation) {
  const RelaxationOptimum optimum = relaxation.optimize({}, +1);
  if (optimum.status == LpStatus::Failed) throw LpSolveError("LP feasibility check: " + optimum.message);
  return optimum.status != LpStatus::Infeasible;
}

double snappedToCap(double upper, const Network& network, const KeyLineSet& key, LineIndex line, bool capacity_rows) {
  double cap = capacity_rows ? network.capacity(line) : kInf;
  if (key.contains(line)) cap = std::min(cap, network.line(line).pmax);
  if (std::isfinite(cap) && std::abs(upper - cap) <= kLpSnapTolerance * (1.0 + cap)) return cap;
  return upper + 0.0;
}

}  // namespace detail

namespace {

using detail::feasible;
using detail::snappedToCap;
using detail::solveBound;

// First non-key line of the last solution whose flow exceeds its pmax, if any.
std::optional<std::size_t> violatedLine(const FlowRelaxation& relaxation, const Network& network,
                                        const KeyLineSet& key) {
  const std::span<const double> flows = relaxation.flows();
  for (std::size_t l = 0; l < flows.size(); ++l) {
    const double pmax = network.line(LineIndex{l}).pmax;
    if (!atMostLimit(std::abs(flows[l]), pmax) && !key.contains(LineIndex{l})) return l;
  }
  return std::nullopt;
}

}  // namespace

FlowRelaxation& LpBoundsEngine::relaxationFor(const KeyLineSet& key) {
  if (!relaxation) {
    FlowRelaxationOptions options;
    options.capacity_rows = capacity_rows;
    relaxation = std::make_unique<FlowRelaxation>(network, key, options);
  } else {
    relaxation->setKeyLines(key);
  }
  return *relaxation;
}

// SPEC §5 `lp`: max / min of each line flow over the relaxation, 2L warm-started solves.
FlowBounds LpBoundsEngine::bounds(const KeyLineSet& key, const Progress& stop) {
  FlowRelaxation& lp = relaxationFor(key);
  FlowBounds result;
  result.lines.resize(network.numLines());
  result.satisficing = true;
  const auto infeasible = [&](std::string why) {
    FlowBounds out;
    out.status = BoundsStatus::Infeasible;
    out.message = std::move(why);
    out.satisficing = false;
    return out;
  };
  if (network.numLines() == 0 && !feasible(lp)) return infeasible("no balanced operating point exists");
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    if (stop.stopRequested()) {
      FlowBounds out;
      out.status = BoundsStatus::Stopped;
      out.message = std::to_string(l) + " of " + std::to_string(network.numLines()) + " lines bounded";
      return out;
    }
    const LineIndex line{l};
    LineFlowBounds& b = result.lines[l];
    std::string why;
    const std::optional<double> upper = solveBound(lp, network, line, +1, why);
    if (!upper) return infeasible(why);
    const std::optional<double> lower = solveBound(lp, network, line, -1, why);
    if (!lower) return infeasible(why);
    b.has_sourcing_sinking = false;
    b.ub = snappedToCap(*upper, network, key, line, capacity_rows);
    b.lb = -snappedToCap(-*lower, network, key, line, capacity_rows) + 0.0;
    b.ub_sourcing = b.ub_sinking = b.ub;
    b.lb_sourcing = b.lb_sinking = b.lb;
    const double pmax = network.line(line).pmax;
    b.ok = atMostLimit(b.ub, pmax) && atMostLimit(negated(b.lb), pmax);
    result.satisficing = result.satisficing && b.ok;
  }
  return result;
}

// Theorem 5.1 with the exact bounds, stopping at the first failing line. An infeasible
// relaxation (the key limits cannot hold anywhere in the range) is not satisficing.
bool LpBoundsEngine::isSatisficing(const KeyLineSet& key, HalfEdgeBuffers& buffers) {
  const std::size_t num_lines = network.numLines();
  // Directions the tightened recursion cannot certify; bit 0: upper, bit 1: lower.
  prepareHalfEdges(network, key, buffers);
  const bool recursion_applies = !findKeyFreeCycle(buffers);
  std::optional<HalfEdgeEvaluator> tightened;
  if (recursion_applies) tightened.emplace(BoundMethod::Tightened, buffers);
  const auto certified = [&](LineIndex line, bool reversed) {
    if (!tightened) return false;
    const double pmax = network.line(line).pmax;
    return atMostLimit(tightened->value(HalfEdgeKind::Sourcing, halfEdge(line, reversed)), pmax) ||
           atMostLimit(tightened->value(HalfEdgeKind::Sinking, halfEdge(line, reversed)), pmax);
  };

  FlowRelaxation* solver = nullptr;  // built on the first line that needs an LP
  const std::size_t first = last_failing_line < num_lines ? last_failing_line : 0;
  for (std::size_t i = 0; i < num_lines; ++i) {
    const LineIndex line{(first + i) % num_lines};
    if (key.contains(line)) continue;  // |P| <= pmax is a row of the relaxation
    const double pmax = network.line(line).pmax;
    for (const int sense : {+1, -1}) {
      if (certified(line, sense < 0)) continue;
      if (!solver) solver = &relaxationFor(key);
      std::string why;
      const std::optional<double> solved = solveBound(*solver, network, line, sense, why);
      if (!solved) return false;
      const double bound = *solved;
      if (!atMostLimit(sense > 0 ? bound : negated(bound), pmax)) {
        last_failing_line = line.value();
        return false;
      }
      if (const auto other = violatedLine(*solver, network, key)) {
        last_failing_line = *other;
        return false;
      }
    }
  }
  // Every line certified without an LP: the verdict still needs a point of the relaxation.
  if (!solver) return feasible(relaxationFor(key));
  return true;
}

}  // namespace cedplan
