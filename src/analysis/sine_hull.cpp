#include "analysis/sine_hull.hpp"

#include <cmath>
#include <numbers>

namespace cedplan::detail {

namespace {
// A cut is used only when it clears the arc's far end by this much: the rounding of the
// test itself (a few ulps of 1) can never validate a cut that cuts a physical state off.
constexpr double kValidityMargin = 1e-12;

// Height of the tangent at t above sin at θ = −a (a > 0): sin t + sin a − cos t·(t + a). It
// increases with t (derivative sin t·(t + a) > 0), so the valid t form an interval [t*(a), π/2].
double clearance(double t, double a) { return std::sin(t) + std::sin(a) - std::cos(t) * (t + a); }

// Fills one side: valid where the far end `far` (≥ 0 means the side is entirely concave or
// convex in its favour) is cleared, up to the first valid point at or past `near_end`.
void fillSide(std::array<bool, kSineHullPoints>& side, double far, double near_end) {
  bool last_taken = false;
  for (std::size_t k = 0; k < kSineHullPoints && !last_taken; ++k) {
    const double t = sineHullPoint(k);
    if (far < 0.0 && clearance(t, -far) < kValidityMargin) continue;
    side[k] = true;
    last_taken = t >= near_end;
  }
}
}  // namespace

double sineHullPoint(std::size_t k) {
  return static_cast<double>(k + 1) * (std::numbers::pi / 2) / static_cast<double>(kSineHullPoints);
}

double sineHullOffset(std::size_t k) {
  const double t = sineHullPoint(k);
  return std::sin(t) - t * std::cos(t);
}

SineHullCuts sineHullCuts(double lower, double upper) {
  SineHullCuts cuts;
  // Upper tangents at t > 0 must clear the arc at the left end θ = lower; lower tangents at
  // −t mirror that at the right end θ = upper.
  fillSide(cuts.upper, lower, upper);
  fillSide(cuts.lower, -upper, -lower);
  return cuts;
}

}  // namespace cedplan::detail
