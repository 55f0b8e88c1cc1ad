#pragma once
// The outer approximation of the sine arc {(θ, sin θ) : θ ∈ [α, β]} ⊂ [−π/2, π/2] used by the
// angle-law relaxation (docs/lp-method.md §5): for each slope a_k of a fixed grid, the slab
// between the arc's two support lines of that slope, i.e. the exact minimum and maximum of
// sin θ − a_k·θ over the domain, padded outward. Every slab contains the arc, and a smaller
// domain gives narrower slabs (a max over a smaller set), so the relaxation only shrinks as the
// domains do. On a domain of one sign the slabs approach the chord as well as the tangents.
#include <array>
#include <cstddef>

namespace cedplan::detail {

inline constexpr std::size_t kSineHullSlopes = 6;

// Slope a_k = cos t_k of the k-th slab, t_k = k·(π/2)/kSineHullSlopes: 1 (the tangent at 0)
// down to cos of the last grid point.
[[nodiscard]] double sineHullSlope(std::size_t k);

// lower ≤ sin θ − a_k·θ ≤ upper for every θ of the domain, both ends attained up to the pad.
struct SineHullSlab {
  double lower = 0.0;
  double upper = 0.0;
};
using SineHullSlabs = std::array<SineHullSlab, kSineHullSlopes>;

// The slabs of the domain [lower, upper] ⊆ [−π/2, π/2] (lower ≤ upper).
[[nodiscard]] SineHullSlabs sineHullSlabs(double lower, double upper);

}  // namespace cedplan::detail
