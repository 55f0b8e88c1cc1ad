// plot_axes: nice ticks worked by hand, degenerate and non-finite data.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "cedplan/report/plot_axes.hpp"

using namespace cedplan;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void checkValues(const AxisTicks& t, const std::vector<double>& expected) {
  REQUIRE(t.values.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(t.values[i] == Approx(expected[i]).margin(1e-12));
}
}  // namespace

TEST_CASE("niceTicks: [0, 1] in five steps of 0.2", "[report][axes]") {
  const AxisTicks t = niceTicks(AxisRange{0.0, 1.0}, 1e-9, 5);
  CHECK(t.step == Approx(0.2).epsilon(1e-12));  // 1/5 = 0.2 = 2 x 10^-1, already nice
  CHECK(t.min == 0.0);
  CHECK(t.max == Approx(1.0).epsilon(1e-12));
  CHECK(t.decimals == 1);
  checkValues(t, {0.0, 0.2, 0.4, 0.6, 0.8, 1.0});
}

TEST_CASE("niceTicks: [-0.37, 1.43] widens to [-0.5, 1.5] in steps of 0.5", "[report][axes]") {
  // span 1.8 / 5 = 0.36 -> next of {1, 2, 5} x 10^k is 0.5; floor(-0.37/0.5) = -1, ceil(1.43/0.5) = 3.
  const AxisTicks t = niceTicks(AxisRange{-0.37, 1.43}, 1e-9, 5);
  CHECK(t.step == Approx(0.5).epsilon(1e-12));
  checkValues(t, {-0.5, 0.0, 0.5, 1.0, 1.5});
  CHECK(t.decimals == 1);
  CHECK(tickLabel(t.values[1], t) == "0");
  CHECK(tickLabel(t.values[0], t) == "-0.5");
}

TEST_CASE("niceTicks: a 227.7 s time axis gets steps of 50", "[report][axes]") {
  // 227.73 / 6 = 37.96 -> 50 (5 x 10^1); ends 0 and 250.
  const AxisTicks t = niceTicks(AxisRange{0.0, 227.73}, 1e-9, 6);
  CHECK(t.step == Approx(50.0).epsilon(1e-12));
  checkValues(t, {0, 50, 100, 150, 200, 250});
  CHECK(t.decimals == 0);
  CHECK(tickLabel(150.0, t) == "150");
}

TEST_CASE("niceTicks: a constant trace is widened to the minimum span around it", "[report][axes]") {
  // [2, 2] with min span 0.1 -> [1.95, 2.05]; 0.1/5 = 0.02; floor(97.5) = 97, ceil(102.5) = 103.
  const AxisTicks t = niceTicks(AxisRange{2.0, 2.0}, 0.1, 5);
  CHECK(t.step == Approx(0.02).epsilon(1e-12));
  CHECK(t.min == Approx(1.94).epsilon(1e-12));
  CHECK(t.max == Approx(2.06).epsilon(1e-12));
  CHECK(t.values.size() == 7);
  CHECK(t.decimals == 2);
  // A flat zero trace at 1e-12 rad/s noise with a 0.01 rad/s minimum span: ticks of 0.002, not 1e-13.
  const AxisTicks flat = niceTicks(AxisRange{-1e-12, 1e-12}, 0.01, 5);
  CHECK(flat.step == Approx(0.002).epsilon(1e-12));
  CHECK(flat.min == Approx(-0.006).epsilon(1e-9));  // centre ~0, +-0.005 -> floor(-2.5) = -3 steps
  CHECK(flat.max == Approx(0.006).epsilon(1e-9));
}

TEST_CASE("finiteExtent skips NaN and infinities; none finite gives [0, 1] ticks", "[report][axes]") {
  const std::vector<double> values{kNaN, 1.0, kInf, -2.0, -kInf};
  const auto e = finiteExtent(values);
  REQUIRE(e);
  CHECK(e->min == -2.0);
  CHECK(e->max == 1.0);
  const std::vector<double> none{kNaN, kInf};
  CHECK_FALSE(finiteExtent(none));
  const AxisTicks t = niceTicks(std::nullopt, 1e-9, 5);
  CHECK(t.min == 0.0);
  CHECK(t.max == Approx(1.0).epsilon(1e-12));
  // Non-finite ends or a reversed range are treated as no data.
  const AxisTicks bad = niceTicks(AxisRange{kNaN, 3.0}, 1e-9, 5);
  CHECK(bad.min == 0.0);
  CHECK(bad.max == Approx(1.0).epsilon(1e-12));
  const AxisTicks reversed = niceTicks(AxisRange{3.0, 1.0}, 1e-9, 5);
  CHECK(reversed.max == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("unite joins extents, either may be absent", "[report][axes]") {
  const auto u = unite(AxisRange{-1, 2}, AxisRange{0, 5});
  REQUIRE(u);
  CHECK(u->min == -1);
  CHECK(u->max == 5);
  CHECK(unite(std::nullopt, AxisRange{1, 2})->min == 1);
  CHECK_FALSE(unite(std::nullopt, std::nullopt));
}

TEST_CASE("tickLabel: scientific for very small steps", "[report][axes]") {
  const AxisTicks t = niceTicks(AxisRange{0.0, 5e-6}, 1e-12, 5);  // step 1e-6
  CHECK(t.step == Approx(1e-6).epsilon(1e-12));
  CHECK(tickLabel(t.values[2], t) == "2e-06");
}

TEST_CASE("niceTicks: data near the ends of the double range gives a few finite ticks (issue 15)", "[report][axes]") {
  const double largest = std::numeric_limits<double>::max();
  for (const AxisRange range : {AxisRange{-8e307, 8e307}, AxisRange{0.0, largest}, AxisRange{-largest, largest},
                                AxisRange{-largest, -largest / 2}}) {
    INFO(range.min << " .. " << range.max);
    const AxisTicks t = niceTicks(range, 0.0);
    CHECK(t.values.size() >= 2);
    CHECK(t.values.size() <= 12);
    CHECK(std::isfinite(t.max - t.min));
    CHECK(t.max > t.min);
    CHECK(std::isfinite(t.step));
    for (const double v : t.values) CHECK(std::isfinite(v));
  }
}
