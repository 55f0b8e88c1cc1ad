#include "analysis/sine_hull.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cedplan::detail {

namespace {
// Each slab is widened by this much (of 1) on both sides: the rounding of sin, cos and acos
// (a few ulps of 1) can then never cut a point of the arc off.
constexpr double kSlabPad = 1e-12;
}  // namespace

double sineHullSlope(std::size_t k) {
  static const std::array<double, kSineHullSlopes> slopes = [] {
    std::array<double, kSineHullSlopes> a{};
    for (std::size_t i = 0; i < kSineHullSlopes; ++i)
      a[i] = std::cos(static_cast<double>(i) * (std::numbers::pi / 2) / static_cast<double>(kSineHullSlopes));
    return a;
  }();
  return slopes[k];
}

SineHullSlabs sineHullSlabs(double lower, double upper) {
  SineHullSlabs slabs;
  for (std::size_t k = 0; k < kSineHullSlopes; ++k) {
    const double a = sineHullSlope(k);
    // g(θ) = sin θ − a·θ has g' = cos θ − a: on [−π/2, π/2] its only interior critical points are
    // +acos(a) (a maximum, g'' = −sin θ < 0) and −acos(a) (a minimum).
    const auto g = [a](double theta) { return std::sin(theta) - a * theta; };
    const double critical = std::acos(std::clamp(a, -1.0, 1.0));
    double lo = std::min(g(lower), g(upper)), hi = std::max(g(lower), g(upper));
    if (critical >= lower && critical <= upper) hi = std::max(hi, g(critical));
    if (-critical >= lower && -critical <= upper) lo = std::min(lo, g(-critical));
    slabs[k] = {lo - kSlabPad, hi + kSlabPad};
  }
  return slabs;
}

}  // namespace cedplan::detail
