#pragma once
// The outer approximation of the sine arc {(θ, sin θ) : θ ∈ [α, β]} ⊂ [−π/2, π/2] used by the
// angle-law relaxation (docs/lp-method.md §4): tangent lines at a fixed grid of points ±t_k.
// The tangent at t > 0 bounds sin from above on [α, β] when it lies above the arc at α (always
// when α ≥ 0, the arc being concave there); the tangent at −t bounds it from below likewise at
// β. A fixed grid keeps the approximation monotone: a smaller interval validates a superset of
// the cuts, so the relaxation only shrinks as the domains do.
#include <array>
#include <cstddef>

namespace cedplan::detail {

inline constexpr std::size_t kSineHullPoints = 12;

// Tangent point t_k = (k + 1)·(π/2)/kSineHullPoints, k < kSineHullPoints.
[[nodiscard]] double sineHullPoint(std::size_t k);

// The cut pair at t_k reads  −c_k ≤ y − cos(t_k)·θ ≤ c_k  with c_k = sin t_k − t_k cos t_k
// (y = f/C); the right side is the upper tangent, the left side the lower one.
[[nodiscard]] double sineHullOffset(std::size_t k);

// Which sides of each cut are valid (and useful) on the domain [lower, upper]: upper[k] for the
// tangent at t_k from above, lower[k] for the tangent at −t_k from below. Valid cuts beyond the
// first one past the domain's end are implied by it on the domain and left out.
struct SineHullCuts {
  std::array<bool, kSineHullPoints> upper{};
  std::array<bool, kSineHullPoints> lower{};
};
[[nodiscard]] SineHullCuts sineHullCuts(double lower, double upper);

}  // namespace cedplan::detail
