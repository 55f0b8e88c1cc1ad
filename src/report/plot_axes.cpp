#include "cedplan/report/plot_axes.hpp"

#include <algorithm>
#include <cmath>

#include "cedplan/report/svg_writer.hpp"

namespace cedplan {

namespace {

// 1, 2 or 5 times a power of ten, the smallest not below `raw` (raw > 0).
double niceStep(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;  // in [1, 10), up to round-off: 1e-6 / 1e-6 may be 1 + 2e-16
  constexpr double kSlack = 1e-9;
  const double nice = fraction <= 1.0 + kSlack ? 1.0 : fraction <= 2.0 + kSlack ? 2.0 : fraction <= 5.0 + kSlack ? 5.0 : 10.0;
  return nice * power;
}

// Spans beyond these are not plotted faithfully anyway; they keep log10/pow finite.
constexpr double kLargestSpan = 1e300;
constexpr double kSmallestSpan = 1e-300;
constexpr double kMostIntervals = 1000.0;

}  // namespace

std::optional<AxisRange> finiteExtent(std::span<const double> values) {
  std::optional<AxisRange> extent;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    if (!extent) {
      extent = AxisRange{v, v};
    } else {
      extent->min = std::min(extent->min, v);
      extent->max = std::max(extent->max, v);
    }
  }
  return extent;
}

std::optional<AxisRange> unite(const std::optional<AxisRange>& a, const std::optional<AxisRange>& b) {
  if (!a) return b;
  if (!b) return a;
  return AxisRange{std::min(a->min, b->min), std::max(a->max, b->max)};
}

AxisTicks niceTicks(const std::optional<AxisRange>& range, double min_span, int target) {
  double lo = range ? range->min : 0.0;
  double hi = range ? range->max : 1.0;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || lo > hi) {
    lo = 0.0;
    hi = 1.0;
  }
  // Data near the ends of the double range (+-8e307): hi - lo would overflow to inf, and so
  // would the number of ticks; the axis is kept within +-kLargestSpan instead.
  lo = std::clamp(lo, -kLargestSpan, kLargestSpan);
  hi = std::clamp(hi, -kLargestSpan, kLargestSpan);
  const double wanted_span = std::clamp(std::isfinite(min_span) ? min_span : 0.0, kSmallestSpan, kLargestSpan);
  if (hi - lo < wanted_span) {
    const double centre = 0.5 * (lo + hi);
    lo = centre - 0.5 * wanted_span;
    hi = centre + 0.5 * wanted_span;
  }
  if (!(hi > lo)) {  // the widening was lost to round-off (a constant trace at 1e300): widen relatively
    const double pad = std::max(std::fabs(lo) * 1e-6, kSmallestSpan);
    lo -= pad;
    hi += pad;
  }
  const double span = std::min(hi - lo, kLargestSpan);
  const double step = niceStep(span / std::max(1, target));
  AxisTicks ticks;
  ticks.step = step;
  ticks.min = std::floor(lo / step) * step;
  ticks.max = std::ceil(hi / step) * step;
  if (ticks.max <= ticks.min) ticks.max = ticks.min + step;
  // At most about 2 x target intervals by construction; the cap keeps any round-off case bounded.
  const double intervals = std::round((ticks.max - ticks.min) / step);
  const bool bounded = intervals >= 1.0 && intervals <= kMostIntervals;
  if (!bounded) ticks.step = ticks.max - ticks.min;  // one interval, the axis ends as ticks
  const long count = bounded ? static_cast<long>(intervals) : 1;
  for (long i = 0; i <= count; ++i) {
    const double v = ticks.min + static_cast<double>(i) * ticks.step;
    ticks.values.push_back(std::fabs(v) < 1e-9 * ticks.step ? 0.0 : v);  // no "-0" or 1e-17 at zero
  }
  ticks.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(ticks.step) + 1e-9)));
  return ticks;
}

std::string tickLabel(double value, const AxisTicks& ticks) {
  if (ticks.step < 1e-4 || ticks.step >= 1e6) return formatSignificant(value, 3);
  return formatNumber(value, ticks.decimals);
}

}  // namespace cedplan
