#pragma once
// Axis ranges and "nice" tick values (steps of 1, 2 or 5 times a power of ten) for the report's
// plots. Every input may hold NaN or infinities (a diverging run, a missing sample): they are
// skipped, and an empty or constant range still gives a drawable axis.
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace cedplan {

struct AxisRange {
  double min = 0.0;
  double max = 1.0;
};

// The finite extent of `values`; nullopt when none is finite.
[[nodiscard]] std::optional<AxisRange> finiteExtent(std::span<const double> values);
// The union of two extents (either may be absent).
[[nodiscard]] std::optional<AxisRange> unite(const std::optional<AxisRange>& a, const std::optional<AxisRange>& b);

struct AxisTicks {
  double min = 0.0;   // axis ends: multiples of step enclosing the data
  double max = 1.0;
  double step = 0.2;
  std::vector<double> values;  // min, min + step, …, max
  int decimals = 1;            // enough to tell neighbouring ticks apart
};

// Ticks for data in `range` (nullopt: no finite data -> [0, 1]). A span below `min_span` is
// widened symmetrically to it (a flat trace of 1e-12 rad/s is drawn as flat, not as noise);
// `target` is the wished number of intervals (about 5).
[[nodiscard]] AxisTicks niceTicks(const std::optional<AxisRange>& range, double min_span, int target = 5);

// A tick label: `decimals` fixed decimals, or scientific for very large or small steps.
[[nodiscard]] std::string tickLabel(double value, const AxisTicks& ticks);

}  // namespace cedplan
