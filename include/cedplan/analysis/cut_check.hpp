#pragma once
#include <optional>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

// A cut V_C | V \ V_C with its imbalance and the capacity of the lines crossing it (Def. 3.5).
struct CriticalCut {
  std::vector<BusIndex> buses;   // V_C, the side with positive imbalance, in bus order
  std::vector<LineIndex> lines;  // lines crossing the cut, in line order
  double imbalance = 0.0;        // Delta P_C = sum of a_k over V_C (> 0)
  double capacity = 0.0;         // sum of C over crossing lines
};

struct CutCheck {
  double delta_omega_com = 0.0;      // eq. (14); 0 with an infinite bus
  std::vector<double> injections;    // frequency-agreement injections a_k, sum 0
  bool equilibrium_excluded = false; // Theorem 3.1: some |Delta P_C| > capacity
  double max_excess = 0.0;           // max over cuts of |Delta P_C| - capacity; 0 unless excluded
  double loadability = 0.0;          // lambda*: largest lambda with lambda*a routable (+inf if a = 0)
  std::optional<CriticalCut> critical_cut;  // the cut binding at lambda* (none if a = 0)
  bool exact = false;                // lossless radial network: Theorem 3.1 is also sufficient
  // Precondition status. false when the inputs are not one finite P_Ref and P0_L per bus (values
  // at infinite buses are ignored), or the network has a non-finite or negative line capacity or
  // (without an infinite bus) damping, or zero total damping. Then no verdict is given: the
  // numbers above are NaN, injections and critical_cut are empty. Check it before using the rest.
  bool finite_inputs = true;
};

// Theorem 3.1 via max-flow/min-cut (SPEC §4), with the loadability margin. Several infinite
// buses are treated as one stiff grid node (the first carries the absorbed imbalance in
// `injections`). Precondition: a network whose lines reference existing buses (checkNetwork);
// no exceptions for such a network, see CutCheck::finite_inputs for inputs it cannot judge.
[[nodiscard]] CutCheck checkCuts(const Network& network, const Injections& inputs);

// Theorem 3.1 at one piece of a piecewise-constant scenario (from its start `at`).
struct PieceCutCheck {
  double at = 0.0;
  CutCheck check;
};

// Theorem 3.1 over every piece of `scenario` (its initial inputs at t = 0, then the inputs after
// each step, one at t = 0 included), and the least loadable.
struct ScenarioCutCheck {
  std::vector<PieceCutCheck> pieces;
  std::size_t worst = 0;  // index of the piece with the least loadability (the first among equals)
  [[nodiscard]] bool equilibriumExcluded() const;  // in some piece
};
[[nodiscard]] ScenarioCutCheck checkScenarioCuts(const Network& network, const Scenario& scenario);

}  // namespace cedplan
