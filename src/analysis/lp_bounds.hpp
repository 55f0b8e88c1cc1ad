#pragma once
// Private engine of BoundMethod::Lp (SPEC §5, docs/lp-method.md): each line's largest and
// smallest flow over the flow relaxation (FlowRelaxation: KCL at every bus, the range box,
// |P| <= pmax on key lines, optionally |P| <= B*V*V on every line), solved exactly by CLP.
//
// One CLP model per network lives in its FlowBoundEvaluator; a new key line set only changes
// column bounds, so every solve (2L per key set) is warm-started from the last basis.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "analysis/half_edge_bounds.hpp"

namespace cedplan {

namespace detail {
// The flow bound of one direction: +1 the largest flow, -1 the smallest (from -> to); nullopt
// when the relaxation is infeasible (message in `why`); throws LpSolveError when CLP fails.
[[nodiscard]] std::optional<double> solveBound(FlowRelaxation& relaxation, const Network& network, LineIndex line,
                                               int sense, std::string& why);
// The same from a remembered basis (FlowRelaxation::optimizeFrom).
[[nodiscard]] std::optional<double> solveBoundFrom(FlowRelaxation& relaxation, const Network& network, LineIndex line,
                                                   int sense, std::string& why, std::vector<unsigned char>& basis,
                                                   FlowRelaxation::WarmStart start);
// True when the relaxation has a point at all (one solve with an empty objective).
[[nodiscard]] bool feasible(FlowRelaxation& relaxation);
// A bound within rounding of the line's own limit (pmax of a key line, B*V*V with the rows)
// is that limit: the basic solution computes it as a sum (1.0000000000020002 for 1).
[[nodiscard]] double snappedToCap(double upper, const Network& network, const KeyLineSet& key, LineIndex line,
                                  bool capacity_rows);
}  // namespace detail

// The LP engine of one network (owned by its FlowBoundEvaluator).
struct LpBoundsEngine {
  LpBoundsEngine(const Network& network, bool capacity_rows) : network(network), capacity_rows(capacity_rows) {}

  // Exact bounds of every line; status Infeasible when the relaxation is empty, Stopped when
  // `stop` asked to stop before a line's LPs; throws LpSolveError when CLP fails.
  [[nodiscard]] FlowBounds bounds(const KeyLineSet& key, const Progress& stop);

  // Theorem 5.1 with the exact bounds. Lines that the tightened Procedure 5.1 already certifies
  // (valid bounds of the same relaxation, so never below the LP's; computed in `buffers`) skip
  // their LPs; any LP solution with a non-key flow beyond pmax refutes the set at once. An
  // empty relaxation is not satisficing (checked by one solve when no line needed an LP).
  [[nodiscard]] bool isSatisficing(const KeyLineSet& key, HalfEdgeBuffers& buffers);

 private:
  // The model with this key set's limits (built on first use, then only its bounds change).
  [[nodiscard]] FlowRelaxation& relaxationFor(const KeyLineSet& key);

  const Network& network;
  bool capacity_rows;
  std::unique_ptr<FlowRelaxation> relaxation;
  std::size_t last_failing_line = 0;  // tested first by the next satisficing test
};

}  // namespace cedplan
