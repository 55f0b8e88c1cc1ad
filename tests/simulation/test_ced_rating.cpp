#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/range_points.hpp"
#include "cedplan/simulation/ced_rating.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

constexpr double kD = 10.0 / std::numbers::pi + 0.001;  // D of every six-bus inverter (R = pi/10, D' = 1e-3)
constexpr double kDLoad = 0.001;
constexpr double kGridGammaMax = 1.1 * 19.0 / 3.5;  // grid-tied3 design: eq. (157) bound 19/3.5, margin 1.1

// Oracle for the enforced line: x >= 0 with gamma(x) x + c x = a for a >= 0 and the gain of
// eq. (138) (ramp start s = (1 - eps) pmax, slope k = (gmax - 1) / (eps pmax)): linear below the
// ramp, k x^2 + (1 - k s + c) x - a = 0 on it, linear above pmax. Signed: p = sign(a) x(|a|).
double enforcedFlow(double a, double c, double pmax, double gmax, double eps) {
  const double abs_a = std::abs(a);
  const double s = (1.0 - eps) * pmax;
  double x = 0.0;
  if (abs_a <= (1.0 + c) * s) {
    x = abs_a / (1.0 + c);
  } else if (abs_a >= (gmax + c) * pmax) {
    x = abs_a / (gmax + c);
  } else {
    const double k = (gmax - 1.0) / (eps * pmax);
    const double b = 1.0 - k * s + c;
    x = (-b + std::sqrt(b * b + 4.0 * k * abs_a)) / (2.0 * k);
  }
  return std::copysign(x, a);
}

double injection(const Injections& in, std::size_t bus) { return in.pref[bus] - in.pload[bus]; }

// Grid-tied3, CED at bus 2 on 2-4 (pmax 3.5): Delta omega = 0 (infinite bus 4); the radial buses
// 1 and 3 give P(1,2) = a_1, P(3,2) = a_3, and bus 2's law gives gamma(|p|) p = a_1 + a_2 + a_3
// for p = P(2,4). Power balance at 2: P_G,2 = P0_L,2 + P(2,1) + P(2,3) + p = P0_L,2 - a_1 - a_3 + p.
double gridTiedPg2(const Injections& in, double gmax, double eps) {
  const double a = injection(in, 0) + injection(in, 1) + injection(in, 2);
  return in.pload[1] - injection(in, 0) - injection(in, 2) + enforcedFlow(a, 0.0, 3.5, gmax, eps);
}

// Six-bus radial, equal D at every bus, common Delta omega = w: P(1,3) = a_1 - D w,
// P(2,3) = a_2 - D w, P(5,4) = a_5 - D w, P(6,4) = a_6 - D w. Summing the laws of {1,2,3} and
// {4,5,6}: 3 D w = a_A - g3(p) p and 3 D w = a_B + g4(p) p for p = P(3,4), with g = gamma at a
// CED end and 1 at a droop end. Power balance: P_G,3 = P0_L,3 + D' w - a_1 - a_2 + 2 D w + p,
// P_G,4 = P0_L,4 + D' w - a_5 - a_6 + 2 D w - p.
struct SixBusState {
  double p = 0.0;
  double w = 0.0;
  double pg3 = 0.0;
  double pg4 = 0.0;
};
SixBusState sixBusState(const Injections& in, bool symmetric, double gmax, double eps) {
  const double a_a = injection(in, 0) + injection(in, 1) + injection(in, 2);
  const double a_b = injection(in, 3) + injection(in, 4) + injection(in, 5);
  SixBusState st;
  // Asymmetric (CED at 3): g3(p) p + p = a_A - a_B. Symmetric: 2 g(p) p = a_A - a_B.
  st.p = symmetric ? enforcedFlow(0.5 * (a_a - a_b), 0.0, 1.0, gmax, eps)
                   : enforcedFlow(a_a - a_b, 1.0, 1.0, gmax, eps);
  const double gp =
      symmetric ? 0.5 * (a_a - a_b) : st.p;  // g4(p) p: gamma p at a CED end 4, p at a droop end
  st.w = (a_b + gp) / (3.0 * kD);
  st.pg3 = in.pload[2] + kDLoad * st.w - injection(in, 0) - injection(in, 1) + 2.0 * kD * st.w + st.p;
  st.pg4 = in.pload[3] + kDLoad * st.w - injection(in, 4) - injection(in, 5) + 2.0 * kD * st.w - st.p;
  return st;
}

struct Envelope {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double x) {
    min = std::min(min, x);
    max = std::max(max, x);
  }
  [[nodiscard]] bool within(double low, double high) const {
    return min >= low - rating_tolerance::kDutySlack && max <= high + rating_tolerance::kDutySlack;
  }
  [[nodiscard]] double shortfall(double low, double high) const {
    return std::max(0.0, max - high) + std::max(0.0, low - min);
  }
};

Envelope oracleDuty(const std::vector<RangePoint>& points,
                    const std::function<double(const Injections&)>& pg) {
  Envelope e;
  for (const RangePoint& pt : points) e.add(pg(pt.inputs));
  return e;
}

// The oracle's outcome of the search for one line: the largest candidate within [low, high],
// else the one with the least shortfall (ties to the larger).
double expectedEpsilon(const std::vector<double>& candidates, double low, double high,
                       const std::function<Envelope(double)>& duty) {
  for (const double eps : candidates)
    if (duty(eps).within(low, high)) return eps;
  double best = candidates.front();
  for (const double eps : candidates)
    if (duty(eps).shortfall(low, high) < duty(best).shortfall(low, high) - rating_tolerance::kDutySlack)
      best = eps;
  return best;
}

std::string fmt4(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

std::vector<RangePoint> stressAndRandom(const Network& net, std::size_t random_count) {
  std::vector<RangePoint> points = lineStressPoints(net).points;
  const std::vector<RangePoint> random = randomRangePoints(net, random_count, 20240611);
  points.insert(points.end(), random.begin(), random.end());
  return points;
}

RangePoint scenarioPoint(const Network& net, const char* name, double t) {
  return {name, inputsAt(net.scenarios()[0], net.numBuses(), t)};
}

const std::vector<double> kCandidates = RatingOptions{}.epsilons;

// The SPEC §8 designs use the faithful Procedure 5.1 bounds with eq. (144) (the tool's default,
// lp with the exact tension LP, gives a smaller gamma_max on grid-tied3: see test_design).
DesignOptions faithfulOptions() {
  DesignOptions options;
  options.search.bounds.method = BoundMethod::Faithful;
  return options;
}

// The SPEC §8 asymmetric design of the six-bus radial network: CED at bus 3 on 3-4, gamma_max 9.9.
Design sixBusAsymmetric(const Network& net) {
  DesignOptions options = faithfulOptions();
  options.placement = PlacementPolicy::Asymmetric;
  return designConfiguration(net, options);
}

}  // namespace

TEST_CASE("CED rating, grid-tied3 worked case: duty in closed form and the epsilon that fits", "[rating]") {
  const Network net = gridTied3();
  const Design design = designConfiguration(net, faithfulOptions());
  REQUIRE(design.valid);
  REQUIRE(design.ced.size() == 1);
  REQUIRE(design.ced[0].gamma_max == Approx(kGridGammaMax).epsilon(1e-12));
  // After the last step of table-6.6: P_Ref,1 = 1, P0_L,3 = 6, so gamma(x) x = 5, P_G,2 = 5 - x.
  const std::vector<RangePoint> points = {scenarioPoint(net, "table-6.6 after 25 s", 30.0)};
  const auto closed_form = [&](double eps) {
    return 5.0 - std::abs(enforcedFlow(-5.0, 0.0, 3.5, kGridGammaMax, eps));
  };
  CHECK(gridTiedPg2(points[0].inputs, kGridGammaMax, 0.2) == Approx(closed_form(0.2)).margin(1e-12));
  // With eps = 0.2 the ramp starts at 2.8; x = 2.9018, so bus 2 needs 2.098 > pg_max = 2.
  CHECK(closed_form(0.2) == Approx(2.0982).margin(1e-4));

  const CedDutyReport at_design = cedDuties(net, controlFromDesign(design), points);
  REQUIRE(at_design.problems.empty());
  REQUIRE(at_design.duties.size() == 1);
  const CedDuty& d = at_design.duties[0];
  CHECK(d.bus == busId(net, "2"));
  CHECK(d.line == lineId(net, "2-4"));
  CHECK(d.points_solved == 1);
  CHECK(d.pg_max_needed == Approx(closed_form(0.2)).margin(1e-9));
  CHECK(d.pg_min_needed == Approx(closed_form(0.2)).margin(1e-9));
  CHECK(d.max_abs_flow == Approx(5.0 - closed_form(0.2)).margin(1e-9));
  CHECK(d.supply_point == "table-6.6 after 25 s");
  CHECK_FALSE(d.within_rating);
  CHECK(d.supply_shortfall == Approx(closed_form(0.2) - 2.0).margin(1e-9));
  CHECK(d.sink_shortfall == 0.0);

  // The largest candidate whose closed form fits pg_max = 2: 0.15 (x = 3.043, P_G = 1.957).
  double expected = 0.0;
  for (const double eps : kCandidates)
    if (closed_form(eps) <= 2.0) {
      expected = eps;
      break;
    }
  CHECK(expected == 0.15);
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  CHECK(r.problems.empty());
  CHECK(r.all_within_rating);
  REQUIRE(r.choices.size() == 1);
  CHECK(r.choices[0].epsilon == expected);
  CHECK(r.control.ced[0].epsilon == expected);
  CHECK(r.choices[0].gamma_max == Approx(kGridGammaMax).epsilon(1e-12));
  CHECK(r.duties[0].pg_max_needed == Approx(closed_form(expected)).margin(1e-9));
  CHECK(r.choices[0].within_rating);
  CHECK(r.choices[0].rating_min == -2.0);
  CHECK(r.choices[0].rating_max == 2.0);
  const std::string& why = r.choices[0].reason;
  INFO(why);
  CHECK_THAT(why, Catch::Contains("reduced from 0.2 to 0.15"));
  CHECK_THAT(why, Catch::Contains("P_G = " + fmt4(closed_form(0.2)) + " > pg_max = 2"));
  CHECK_THAT(why, Catch::Contains("'table-6.6 after 25 s'"));
  CHECK_THAT(why, Catch::Contains(fmt4(closed_form(expected))));

  // With candidates {0.2, 0.1} only: the line settles at 3.19, P_G,2 = 1.810.
  RatingOptions coarse;
  coarse.epsilons = {0.1, 0.2};
  const RatingResult r2 = rateCedInverters(net, design, points, coarse);
  CHECK(r2.choices[0].epsilon == 0.1);
  CHECK(r2.duties[0].max_abs_flow ==
        Approx(std::abs(enforcedFlow(-5.0, 0.0, 3.5, kGridGammaMax, 0.1))).margin(1e-9));
  CHECK(r2.duties[0].max_abs_flow == Approx(3.190).margin(1e-3));
  CHECK(r2.duties[0].pg_max_needed == Approx(closed_form(0.1)).margin(1e-9));
}

TEST_CASE("CED rating, grid-tied3 over its range: no epsilon fits, the rating tends to the |P| -> pmax limit",
          "[rating]") {
  const Network net = gridTied3();
  const Design design = designConfiguration(net, faithfulOptions());
  REQUIRE(design.valid);
  const std::vector<RangePoint> points = stressAndRandom(net, 40);
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  REQUIRE(r.problems.empty());
  CHECK_FALSE(r.all_within_rating);
  REQUIRE(r.choices.size() == 1);
  const auto duty = [&](double eps) {
    return oracleDuty(points, [&](const Injections& in) { return gridTiedPg2(in, kGridGammaMax, eps); });
  };
  const double expected = expectedEpsilon(kCandidates, -2.0, 2.0, duty);
  CHECK(expected == 0.01);
  CHECK(r.choices[0].epsilon == expected);
  CHECK_FALSE(r.choices[0].within_rating);
  CHECK(r.duties[0].pg_max_needed == Approx(duty(expected).max).margin(1e-9));
  CHECK(r.duties[0].pg_min_needed == Approx(duty(expected).min).margin(1e-9));
  CHECK(r.choices[0].rating_max == Approx(std::max(2.0, duty(expected).max)).margin(1e-9));
  CHECK(r.choices[0].rating_min == Approx(std::min(-2.0, duty(expected).min)).margin(1e-9));
  // As eps -> 0 the line carries min(|A|, pmax) toward the grid (A = a_1 + a_2 + a_3), so
  // P_G,2 -> P_Ref,2 - A + sign(A) min(|A|, 3.5); on the ramp |P| >= (1 - eps) pmax, so the
  // duty at eps is within eps * pmax of that limit.
  Envelope limit;
  for (const RangePoint& pt : points) {
    const double a = injection(pt.inputs, 0) + injection(pt.inputs, 1) + injection(pt.inputs, 2);
    limit.add(pt.inputs.pref[1] - a + std::copysign(std::min(std::abs(a), 3.5), a));
  }
  CHECK(std::abs(r.duties[0].pg_max_needed - limit.max) <= 0.01 * 3.5);
  CHECK(std::abs(r.duties[0].pg_min_needed - limit.min) <= 0.01 * 3.5);
  INFO(r.choices[0].reason);
  CHECK_THAT(r.choices[0].reason, Catch::Contains("no epsilon in [0.01, 0.2]"));
  CHECK_THAT(r.choices[0].reason, Catch::Contains("rating of [" + fmt4(r.choices[0].rating_min) + ", " +
                                                  fmt4(r.choices[0].rating_max) + "]"));
}

TEST_CASE("CED rating, six-bus radial: the load shift pushes bus 3 below pg_min for every epsilon",
          "[rating]") {
  const Network net = sixBusRadial();
  const Design design = sixBusAsymmetric(net);
  REQUIRE(design.valid);
  REQUIRE(design.ced.size() == 1);
  REQUIRE(design.ced[0].assignment.bus == busId(net, "3"));
  REQUIRE(design.ced[0].gamma_max == Approx(9.9).epsilon(1e-12));

  // After the step of load-shift-to-bus-4: a_A = 1.75 = -a_B, so gamma(p) p + p = 3.5, on the
  // ramp 44.5 p^2 - 33.6 p - 3.5 = 0; 3 D w = p - 1.75 and P_G,3 = 0.25 + D' w - 2 + 2 D w + p.
  const RangePoint shifted = scenarioPoint(net, "load-shift-to-bus-4 after the step", 2.0);
  const double p = (33.6 + std::sqrt(33.6 * 33.6 + 4.0 * 44.5 * 3.5)) / (2.0 * 44.5);
  const double w = (p - 1.75) / (3.0 * kD);
  const double pg3 = 0.25 + kDLoad * w - 2.0 + 2.0 * kD * w + p;
  CHECK(pg3 == Approx(-1.5037).margin(1e-4));  // the simulator's pg_min_seen (test_spec_scenarios)
  CHECK(sixBusState(shifted.inputs, false, 9.9, 0.2).pg3 == Approx(pg3).margin(1e-12));

  std::vector<RangePoint> points = stressAndRandom(net, 60);
  points.push_back(scenarioPoint(net, "load-shift-to-bus-4 before the step", 0.0));
  points.push_back(shifted);

  const CedDutyReport at_design = cedDuties(net, controlFromDesign(design), points);
  REQUIRE(at_design.problems.empty());
  const auto duty = [&](double eps) {
    return oracleDuty(points, [&](const Injections& in) { return sixBusState(in, false, 9.9, eps).pg3; });
  };
  CHECK(at_design.duties[0].points_solved == points.size());
  CHECK(at_design.duties[0].pg_max_needed == Approx(duty(0.2).max).margin(1e-9));
  CHECK(at_design.duties[0].pg_min_needed == Approx(duty(0.2).min).margin(1e-9));
  CHECK(at_design.duties[0].pg_min_needed <= pg3 + 1e-9);
  // Which points push bus 3 outside [-1, 1] at eps = 0.2: the shifted scenario point is one.
  std::size_t outside = 0;
  for (const RangePoint& pt : points) {
    const double x = sixBusState(pt.inputs, false, 9.9, 0.2).pg3;
    outside += (x < -1.0 || x > 1.0) ? 1 : 0;
  }
  CHECK(outside >= 1);
  CHECK_FALSE(at_design.duties[0].within_rating);

  // As eps -> 0, p -> 1 at the shifted point and P_G,3 -> (5/3)(1 - 1.75) + D' w = -1.25008 < -1:
  // no epsilon can fit, and the least extra rating comes with the smallest candidate.
  const double expected = expectedEpsilon(kCandidates, -1.0, 1.0, duty);
  CHECK(expected == 0.01);
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  REQUIRE(r.problems.empty());
  CHECK_FALSE(r.all_within_rating);
  REQUIRE(r.choices.size() == 1);
  CHECK(r.choices[0].epsilon == expected);
  CHECK(r.choices[0].gamma_max == Approx(9.9).epsilon(1e-12));
  CHECK(r.duties[0].pg_max_needed == Approx(duty(expected).max).margin(1e-9));
  CHECK(r.duties[0].pg_min_needed == Approx(duty(expected).min).margin(1e-9));
  CHECK(r.choices[0].rating_min == Approx(std::min(-1.0, duty(expected).min)).margin(1e-9));
  CHECK(r.choices[0].rating_max == Approx(std::max(1.0, duty(expected).max)).margin(1e-9));
  INFO(r.choices[0].reason);
  CHECK_THAT(r.choices[0].reason,
             Catch::Contains("no epsilon in [0.01, 0.2] keeps P_G of bus 3 within [-1, 1]"));
  CHECK_THAT(r.choices[0].reason, Catch::Contains("gamma_max = 9.9"));
}

TEST_CASE("CED rating, six-bus radial at the shifted point alone: rating consistent with |P| -> pmax",
          "[rating]") {
  const Network net = sixBusRadial();
  const Design design = sixBusAsymmetric(net);
  const std::vector<RangePoint> points = {scenarioPoint(net, "load-shift-to-bus-4 after the step", 2.0)};
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  REQUIRE(r.problems.empty());
  REQUIRE(r.choices.size() == 1);
  CHECK(r.choices[0].epsilon == 0.01);
  const double need = sixBusState(points[0].inputs, false, 9.9, 0.01).pg3;
  CHECK(r.duties[0].pg_min_needed == Approx(need).margin(1e-9));
  // p in [(1 - eps) pmax, pmax] = [0.99, 1]: P_G,3 in [(5/3)(0.99 - 1.75) + ..., limit].
  const double limit = (5.0 / 3.0) * (1.0 - 1.75) + kDLoad * (1.0 - 1.75) / (3.0 * kD);
  CHECK(need <= limit);
  CHECK(need >= (5.0 / 3.0) * (0.99 - 1.75) + kDLoad * (0.99 - 1.75) / (3.0 * kD));
  CHECK(r.choices[0].rating_min == Approx(need).margin(1e-9));
  CHECK(r.choices[0].rating_max == 1.0);
}

TEST_CASE("CED rating, six-bus radial without an active constraint keeps the design epsilon", "[rating]") {
  const Network net = sixBusRadial();
  const Design design = sixBusAsymmetric(net);
  // Before the step: a_A = 0.75 = -a_B, so 2p = 1.5 below the ramp (0.8): p = 0.75, w = 0, P_G,3 = 0.
  Injections quiet = inputsAt(net.scenarios()[0], net.numBuses(), 0.0);
  quiet.pload[2] = 1.5;  // a_A = 0.5 = -a_B: p = 0.5, w = 0, P_G,3 = 1.5 - 2 + 0.5 = 0
  quiet.pload[3] = 1.5;
  const std::vector<RangePoint> points = {scenarioPoint(net, "before the step", 0.0), {"lighter tie", quiet}};
  CHECK(sixBusState(points[0].inputs, false, 9.9, 0.2).p == Approx(0.75).margin(1e-12));
  CHECK(sixBusState(points[1].inputs, false, 9.9, 0.2).p == Approx(0.5).margin(1e-12));
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  REQUIRE(r.problems.empty());
  CHECK(r.all_within_rating);
  REQUIRE(r.choices.size() == 1);
  CHECK(r.choices[0].epsilon == 0.2);
  CHECK(r.duties[0].max_abs_flow == Approx(0.75).margin(1e-9));
  CHECK(r.duties[0].pg_min_needed == Approx(sixBusState(points[1].inputs, false, 9.9, 0.2).pg3).margin(1e-9));
  CHECK(r.duties[0].pg_max_needed == Approx(0.0).margin(1e-9));
  INFO(r.choices[0].reason);
  CHECK_THAT(r.choices[0].reason,
             Catch::Contains("epsilon = 0.2 (design) keeps P_G of bus 3 within [-1, 1]"));
  CHECK_THAT(r.choices[0].reason, Catch::Contains("never active (max |P(3-4)| = 0.75 <= ramp start 0.8)"));
}

TEST_CASE("CED rating, symmetric placement: both ends share one epsilon, duties in closed form", "[rating]") {
  const Network net = sixBusRadial();
  DesignOptions options = faithfulOptions();
  options.placement = PlacementPolicy::Symmetric;
  const Design design = designConfiguration(net, options);
  REQUIRE(design.valid);
  REQUIRE(design.ced.size() == 2);
  const double gmax = 5.0 * 1.1;  // SPEC §8: symmetric bound 5
  std::vector<RangePoint> points = stressAndRandom(net, 30);
  points.push_back(scenarioPoint(net, "load-shift-to-bus-4 after the step", 2.0));
  // At the shifted point: 2 gamma(p) p = 3.5, w = 0, P_G,3 = p - 1.75 = -0.9026, within [-1, 1].
  CHECK(sixBusState(points.back().inputs, true, gmax, 0.2).pg3 == Approx(-0.9026).margin(1e-4));
  const auto duty3 = [&](double eps) {
    return oracleDuty(points, [&](const Injections& in) { return sixBusState(in, true, gmax, eps).pg3; });
  };
  const auto duty4 = [&](double eps) {
    return oracleDuty(points, [&](const Injections& in) { return sixBusState(in, true, gmax, eps).pg4; });
  };
  // Both ends have [pg_min, pg_max] = [-1, 1]; the group fits iff the union of the two does.
  const auto both = [&](double eps) {
    Envelope e = duty3(eps);
    e.add(duty4(eps).min);
    e.add(duty4(eps).max);
    return e;
  };
  const double expected = expectedEpsilon(kCandidates, -1.0, 1.0, both);
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  REQUIRE(r.problems.empty());
  REQUIRE(r.choices.size() == 2);
  CHECK(r.choices[0].epsilon == expected);
  CHECK(r.choices[1].epsilon == expected);
  CHECK(r.duties[0].pg_min_needed == Approx(duty3(expected).min).margin(1e-9));
  CHECK(r.duties[0].pg_max_needed == Approx(duty3(expected).max).margin(1e-9));
  CHECK(r.duties[1].pg_min_needed == Approx(duty4(expected).min).margin(1e-9));
  CHECK(r.duties[1].pg_max_needed == Approx(duty4(expected).max).margin(1e-9));
  CHECK_THAT(r.choices[0].reason, Catch::Contains("shared by both CED ends of line 3-4"));
}

TEST_CASE("CED rating: points without a steady state are problems, not crashes", "[rating]") {
  const Network net = sixBusRadial();
  const Design design = sixBusAsymmetric(net);
  Injections overload = inputsAt(net.scenarios()[0], net.numBuses(), 0.0);
  overload.pload[4] = 10.0;  // bus 5 draws 10 over line 4-5 of capacity 2: no steady state
  const std::vector<RangePoint> points = {
      scenarioPoint(net, "before the step", 0.0), {"overload at 5", overload}, {"malformed", {{1.0}, {0.0}}}};
  const CedDutyReport report = cedDuties(net, controlFromDesign(design), points);
  CHECK(report.unsolved_points == std::vector<std::size_t>{1, 2});
  REQUIRE(report.problems.size() == 2);
  CHECK_THAT(report.problems[0], Catch::Contains("'overload at 5': no steady state"));
  CHECK_THAT(report.problems[1], Catch::Contains("'malformed'"));
  CHECK(report.duties[0].points_solved == 1);
  const RatingResult r = rateCedInverters(net, design, points, RatingOptions{});
  CHECK_FALSE(r.all_within_rating);
  CHECK(r.problems.size() == 2);
  CHECK(r.choices.size() == 1);
}

TEST_CASE("CED rating: invalid options and configurations are reported", "[rating]") {
  RatingOptions bad;
  bad.epsilons = {0.2, 1.5, 0.0};
  const std::vector<OptionProblem> problems = ratingOptionProblems(bad);
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].message() == "epsilons[1] = 1.5: must satisfy 0 < epsilons[1] < 1");
  CHECK(problems[1].message() == "epsilons[2] = 0: must satisfy 0 < epsilons[2] < 1");
  bad.epsilons.clear();
  REQUIRE(ratingOptionProblems(bad).size() == 1);
  CHECK(ratingOptionProblems(bad)[0].option == "epsilons");
  CHECK(ratingOptionProblems(RatingOptions{}).empty());

  const Network net = sixBusRadial();
  const Design design = sixBusAsymmetric(net);
  bad.epsilons = {0.2, 1.5, 0.0};
  const RatingResult r = rateCedInverters(net, design, {}, bad);
  CHECK_FALSE(r.all_within_rating);
  CHECK(r.problems.size() == 2);
  CHECK(r.choices.empty());

  const ControlConfiguration wrong{{cedAt(net, "3", "4-5", 2.0, 0.2)}};  // 4-5 is not incident to 3
  const CedDutyReport report = cedDuties(net, wrong, {scenarioPoint(net, "before", 0.0)});
  CHECK(report.duties.empty());
  CHECK_FALSE(report.problems.empty());
}

TEST_CASE("CED rating is deterministic", "[rating]") {
  const Network net = sixBusRadial();
  const Design design = sixBusAsymmetric(net);
  const std::vector<RangePoint> points = stressAndRandom(net, 90);
  REQUIRE(points.size() >= 100);
  const RatingResult a = rateCedInverters(net, design, points, RatingOptions{});
  const RatingResult b = rateCedInverters(net, design, points, RatingOptions{});
  REQUIRE(a.choices.size() == b.choices.size());
  for (std::size_t j = 0; j < a.choices.size(); ++j) {
    CHECK(a.choices[j].epsilon == b.choices[j].epsilon);
    CHECK(a.choices[j].reason == b.choices[j].reason);
    CHECK(a.duties[j].pg_max_needed == b.duties[j].pg_max_needed);
    CHECK(a.duties[j].pg_min_needed == b.duties[j].pg_min_needed);
    CHECK(a.duties[j].supply_point == b.duties[j].supply_point);
    CHECK(a.duties[j].sink_point == b.duties[j].sink_point);
  }
  CHECK(a.problems == b.problems);
}
