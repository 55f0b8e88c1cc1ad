#pragma once
#include <numbers>

namespace cedplan {

// An interval of a line's angle difference θ = δ_from − δ_to (rad) that every state the
// angle-law bounds cover satisfies (docs/lp-method.md §4). The cohesive region is [−π/2, π/2].
struct AngleDomain {
  double lower = -std::numbers::pi / 2;
  double upper = std::numbers::pi / 2;
};

}  // namespace cedplan
