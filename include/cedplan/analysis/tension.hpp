#pragma once
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/placement.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// Bounds on the tension of key line (k, m) seen from its CED end k, rad/s.
struct TensionBounds {
  double tau_max = 0.0;
  double tau_min = 0.0;
};

// Lemma 6.1, eqs. (144)-(145), with the directed Procedure 5.1 bounds of the key line set.
[[nodiscard]] TensionBounds tensionBounds(const Network& network, const FlowBounds& bounds,
                                          LineIndex line, BusIndex ced_end);

// Definition 6.7, eq. (157): the least gamma_max that enforces the line's constraint.
[[nodiscard]] double requiredGammaMax(const Network& network, LineIndex line, BusIndex ced_end,
                                      Placement placement, const TensionBounds& tension);

}  // namespace cedplan
