#pragma once
// Private engine of BoundMethod::Lp (SPEC §5, docs/lp-method.md): each line's largest and
// smallest flow over the flow relaxation (FlowRelaxation: KCL at every bus, the range box,
// |P| <= pmax on key lines, optionally |P| <= B*V*V on every line), solved exactly by CLP.
//
// One CLP model per network lives in the BoundsWorkspace; a new key line set only changes
// column bounds, so every solve (2L per key set) is warm-started from the last basis.
#include <cstddef>
#include <memory>
#include <vector>

#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

struct LpBoundsCache {
  std::unique_ptr<FlowRelaxation> relaxation;
  bool capacity_rows = true;
  std::vector<double> fingerprint;  // the network data the model was built from
  std::vector<double> scratch;      // fingerprint of the network asked for
  std::size_t last_failing_line = 0;  // tested first by the next satisficing test
};

// The workspace's relaxation for this network, key line set and rows (rebuilt only when the
// network data or the rows option differ from the last call).
[[nodiscard]] FlowRelaxation& lpRelaxationFor(const Network& network, const KeyLineSet& key,
                                              bool capacity_rows, LpBoundsCache& cache);

// Exact bounds of every line; status Infeasible when the relaxation is empty; throws
// LpSolveError when CLP fails.
[[nodiscard]] FlowBounds lpBoundLineFlows(const Network& network, const KeyLineSet& key,
                                          bool capacity_rows, BoundsWorkspace& workspace);

// Theorem 5.1 with the exact bounds. Lines that the tightened Procedure 5.1 already certifies
// (valid bounds of the same relaxation, so never below the LP's) skip their LPs; any LP
// solution with a non-key flow beyond pmax refutes the set at once. An empty relaxation is
// not satisficing (checked by one solve when no line needed an LP).
[[nodiscard]] bool lpIsConstraintSatisficing(const Network& network, const KeyLineSet& key,
                                             bool capacity_rows, BoundsWorkspace& workspace);

}  // namespace cedplan
