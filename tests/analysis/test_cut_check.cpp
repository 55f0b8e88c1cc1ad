// Theorem 3.1 cut check (SPEC §4): worked examples, hand-worked 2-/3-bus cases with closed-form
// answers, and a brute-force oracle over every cut of random small networks.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "cedplan/analysis/cut_check.hpp"
#include "support/brute_force_cuts.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

namespace {

constexpr double kTight = 1e-12;  // closed-form values: only rounding of a few operations
constexpr double kOracle = 1e-9;  // against the brute-force enumeration (SPEC tolerance of the check)
constexpr double kInf = std::numeric_limits<double>::infinity();

Bus droopInverter(const char* id, double droop_gain, double voltage = 1.0) {
  Bus bus;
  bus.id = id;
  bus.kind = BusKind::Inverter;
  bus.droop_gain = droop_gain;
  bus.load_damping = 0.0;
  bus.voltage = voltage;
  bus.pg_min = -10.0;
  bus.pg_max = 10.0;
  bus.pl_max = 10.0;
  return bus;
}

Line tie(std::size_t from, std::size_t to, double susceptance, const char* id) {
  Line line;
  line.id = id;
  line.from = BusIndex{from};
  line.to = BusIndex{to};
  line.susceptance = susceptance;
  line.pmax = 0.5 * susceptance;
  return line;
}

std::vector<BusIndex> buses(std::initializer_list<std::size_t> indices) {
  std::vector<BusIndex> out;
  for (const std::size_t i : indices) out.push_back(BusIndex{i});
  return out;
}

// Two droop inverters, R = 0.5 and 0.25 (D = 2 and 4, D' = 0), V = 1 and 1.25, B = 1.2:
// C = 1.2 * 1 * 1.25 = 1.5.
Network twoBus() {
  return Network("two-bus", {droopInverter("1", 0.5), droopInverter("2", 0.25, 1.25)}, {tie(0, 1, 1.2, "1-2")});
}

// Triangle of droop inverters with R = 1 (D = 1), V = 1: C(1-2) = C(1-3) = 1, C(2-3) = 2.
Network triangle() {
  return Network("triangle", {droopInverter("1", 1.0), droopInverter("2", 1.0), droopInverter("3", 1.0)},
                 {tie(0, 1, 1.0, "1-2"), tie(0, 2, 1.0, "1-3"), tie(1, 2, 2.0, "2-3")});
}

}  // namespace

TEST_CASE("cuts: six-bus radial after the load shift, SPEC worked example", "[cuts]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Injections inputs{{1, 1, 0, 0, 1, 1}, {0, 0, 0.25, 2.75, 0.5, 0.5}};
  const CutCheck check = checkCuts(net, inputs);

  REQUIRE(check.finite_inputs);
  CHECK(check.delta_omega_com == Approx(0.0).margin(kTight));
  const std::vector<double> expected_a{1, 1, -0.25, -2.75, 0.5, 0.5};
  REQUIRE(check.injections.size() == expected_a.size());
  for (std::size_t k = 0; k < expected_a.size(); ++k)
    CHECK(check.injections[k] == Approx(expected_a[k]).epsilon(kTight).margin(kTight));
  CHECK(check.equilibrium_excluded);
  CHECK(check.max_excess == Approx(1.75 - 1.5).epsilon(kTight));  // the cut {1,2,3}: 1.75 > 1.5
  CHECK(check.loadability == Approx(1.5 / 1.75).epsilon(kTight));
  REQUIRE(check.critical_cut.has_value());
  CHECK(check.critical_cut->buses == std::vector<BusIndex>{busId(net, "1"), busId(net, "2"), busId(net, "3")});
  CHECK(check.critical_cut->lines == std::vector<LineIndex>{lineId(net, "3-4")});
  CHECK(check.critical_cut->imbalance == Approx(1.75).epsilon(kTight));
  CHECK(check.critical_cut->capacity == Approx(1.5).epsilon(kTight));
  CHECK(check.exact);
}

TEST_CASE("cuts: six-bus radial before the load shift is not excluded", "[cuts]") {
  // a = P_Ref - P0_L = (1, 1, -1.25, -1.75, 0.5, 0.5), sum 0, so dw_COM = 0. The network is radial,
  // so the routing of a is unique: each line carries the injection of the subtree on its from side,
  //   f(1-3) = a1 = 1, f(2-3) = a2 = 1, f(3-4) = a1 + a2 + a3 = 0.75, f(4-5) = -a5 = -0.5, f(4-6) = -0.5,
  // and lambda*a is routable iff lambda |f_l| <= C_l on every line:
  //   lambda* = min(2/1, 2/1, 1.5/0.75, 2/0.5, 2/0.5) = 2, attained by lines 1-3, 2-3 and 3-4 (a tie).
  const Network net = cedplan::testing::sixBusRadial();
  const Injections inputs{{1, 1, 0, 0, 1, 1}, {0, 0, 1.25, 1.75, 0.5, 0.5}};
  const CutCheck check = checkCuts(net, inputs);

  REQUIRE(check.finite_inputs);
  CHECK(check.delta_omega_com == Approx(0.0).margin(kTight));
  CHECK_FALSE(check.equilibrium_excluded);
  CHECK(check.max_excess == 0.0);
  CHECK(check.loadability == Approx(2.0).epsilon(kTight));
  REQUIRE(check.critical_cut.has_value());
  REQUIRE(check.critical_cut->lines.size() == 1);
  const LineIndex binding = check.critical_cut->lines.front();
  CHECK((binding == lineId(net, "1-3") || binding == lineId(net, "2-3") || binding == lineId(net, "3-4")));
  CHECK(check.critical_cut->capacity / check.critical_cut->imbalance == Approx(2.0).epsilon(kTight));
  CHECK(check.exact);
}

TEST_CASE("cuts: two buses with a nonzero centre-of-mass frequency", "[cuts]") {
  // D = (2, 4), sum 6. P_Ref = (3, 0), P0_L = 0: dw_COM = 3/6 = 0.5, a = (3 - 2*0.5, 0 - 4*0.5) = (2, -2).
  // The only cut {1} needs 2 > C = 1.5: excluded, excess 0.5, lambda* = 1.5/2 = 0.75.
  const Network net = twoBus();
  const CutCheck check = checkCuts(net, {{3, 0}, {0, 0}});
  REQUIRE(check.finite_inputs);
  CHECK(check.delta_omega_com == Approx(0.5).epsilon(kTight));
  REQUIRE(check.injections.size() == 2);
  CHECK(check.injections[0] == Approx(2.0).epsilon(kTight));
  CHECK(check.injections[1] == Approx(-2.0).epsilon(kTight));
  CHECK(check.equilibrium_excluded);
  CHECK(check.max_excess == Approx(0.5).epsilon(kTight));
  CHECK(check.loadability == Approx(0.75).epsilon(kTight));
  REQUIRE(check.critical_cut.has_value());
  CHECK(check.critical_cut->buses == buses({0}));
  CHECK(check.critical_cut->lines == std::vector<LineIndex>{LineIndex{0}});
  CHECK(check.critical_cut->imbalance == Approx(2.0).epsilon(kTight));
  CHECK(check.critical_cut->capacity == Approx(1.5).epsilon(kTight));
  CHECK(check.exact);

  SECTION("P_Ref = (2, 0): dw_COM = 1/3, a = (4/3, -4/3), lambda* = 1.5 / (4/3) = 1.125, not excluded") {
    const CutCheck lighter = checkCuts(net, {{2, 0}, {0, 0}});
    CHECK(lighter.delta_omega_com == Approx(1.0 / 3.0).epsilon(kTight));
    CHECK_FALSE(lighter.equilibrium_excluded);
    CHECK(lighter.max_excess == 0.0);
    CHECK(lighter.loadability == Approx(1.125).epsilon(kTight));
    REQUIRE(lighter.critical_cut.has_value());
    CHECK(lighter.critical_cut->imbalance == Approx(4.0 / 3.0).epsilon(kTight));
  }
  SECTION("P_Ref proportional to D = (1, 2): dw_COM = 0.5, a = 0, lambda* = +inf, no critical cut") {
    const CutCheck balanced = checkCuts(net, {{1, 2}, {0, 0}});
    CHECK(balanced.delta_omega_com == Approx(0.5).epsilon(kTight));
    CHECK_FALSE(balanced.equilibrium_excluded);
    CHECK(balanced.max_excess == 0.0);
    CHECK(balanced.loadability == kInf);
    CHECK_FALSE(balanced.critical_cut.has_value());
  }
}

TEST_CASE("cuts: triangle with a two-line critical cut and dw_COM != 0", "[cuts]") {
  // D = (1, 1, 1). P_Ref = (4, 0, 0): dw_COM = 4/3, a = (8/3, -4/3, -4/3). Cuts (3 buses: each is
  // one bus and its complement): {1}: C = 1 + 1 = 2, ratio 2/(8/3) = 0.75; {2}, {3}: C = 3, ratio
  // 3/(4/3) = 2.25. Excluded with excess 8/3 - 2 = 2/3; lambda* = 0.75 across lines 1-2 and 1-3.
  const Network net = triangle();
  const CutCheck check = checkCuts(net, {{4, 0, 0}, {0, 0, 0}});
  REQUIRE(check.finite_inputs);
  CHECK(check.delta_omega_com == Approx(4.0 / 3.0).epsilon(kTight));
  CHECK(check.injections[0] == Approx(8.0 / 3.0).epsilon(kTight));
  CHECK(check.injections[1] == Approx(-4.0 / 3.0).epsilon(kTight));
  CHECK(check.equilibrium_excluded);
  CHECK(check.max_excess == Approx(2.0 / 3.0).epsilon(kTight));
  CHECK(check.loadability == Approx(0.75).epsilon(kTight));
  REQUIRE(check.critical_cut.has_value());
  CHECK(check.critical_cut->buses == buses({0}));
  CHECK(check.critical_cut->lines == std::vector<LineIndex>{LineIndex{0}, LineIndex{1}});
  CHECK(check.critical_cut->imbalance == Approx(8.0 / 3.0).epsilon(kTight));
  CHECK(check.critical_cut->capacity == Approx(2.0).epsilon(kTight));
  CHECK_FALSE(check.exact);
}

TEST_CASE("cuts: grid-tied three-bus, the tie line 2-4 is the critical cut", "[cuts]") {
  // Infinite bus 4: dw_COM = 0, a_k = P_Ref - P0_L elsewhere, a_4 = -(sum of the others).
  // P_Ref,1 = 1, P0_L,3 = 6: a = (1, 0, -6, 5). C(1-2) = C(2-3) = 20, C(2-4) = 4. Cuts: {4}: 5 vs 4
  // (ratio 0.8); {1}: 1 vs 20; {3}: 6 vs 20; {1,2}: 1 vs 24; {2,3}: 6 vs 24; {1,3}: 5 vs 40.
  // Excluded, excess 5 - 4 = 1, lambda* = 4/5 = 0.8 across line 2-4 with the grid on the positive side.
  const Network net = cedplan::testing::gridTied3();
  const BusIndex grid = busId(net, "4");
  const CutCheck check = checkCuts(net, {{1, 0, 0, 0}, {0, 0, 6, 0}});
  REQUIRE(check.finite_inputs);
  CHECK(check.delta_omega_com == 0.0);
  const std::vector<double> expected_a{1, 0, -6, 5};
  for (std::size_t k = 0; k < expected_a.size(); ++k)
    CHECK(check.injections[k] == Approx(expected_a[k]).epsilon(kTight).margin(kTight));
  CHECK(check.equilibrium_excluded);
  CHECK(check.max_excess == Approx(1.0).epsilon(kTight));
  CHECK(check.loadability == Approx(0.8).epsilon(kTight));
  REQUIRE(check.critical_cut.has_value());
  CHECK(check.critical_cut->buses == std::vector<BusIndex>{grid});
  CHECK(check.critical_cut->lines == std::vector<LineIndex>{lineId(net, "2-4")});
  CHECK(check.critical_cut->imbalance == Approx(5.0).epsilon(kTight));
  CHECK(check.critical_cut->capacity == Approx(4.0).epsilon(kTight));
  CHECK(check.exact);

  SECTION("P0_L,3 = 4: a = (1, 0, -4, 3), lambda* = 4/3 at 2-4, not excluded") {
    const CutCheck lighter = checkCuts(net, {{1, 0, 0, 0}, {0, 0, 4, 0}});
    CHECK_FALSE(lighter.equilibrium_excluded);
    CHECK(lighter.max_excess == 0.0);
    CHECK(lighter.loadability == Approx(4.0 / 3.0).epsilon(kTight));
    REQUIRE(lighter.critical_cut.has_value());
    CHECK(lighter.critical_cut->lines == std::vector<LineIndex>{lineId(net, "2-4")});
    CHECK(lighter.critical_cut->imbalance == Approx(3.0).epsilon(kTight));
  }
  SECTION("inputs given at the infinite bus are ignored: it absorbs the imbalance") {
    const CutCheck ignored = checkCuts(net, {{1, 0, 0, 100}, {0, 0, 6, 7}});
    CHECK(ignored.injections[grid.value()] == Approx(5.0).epsilon(kTight));
    CHECK(ignored.loadability == Approx(0.8).epsilon(kTight));
  }
}

TEST_CASE("cuts: the SPEC scenario's inputs before and after the step", "[cuts]") {
  const Network net = cedplan::testing::sixBusRadial();
  const Scenario* scenario = net.findScenario("load-shift-to-bus-4");
  REQUIRE(scenario != nullptr);
  const CutCheck before = checkCuts(net, inputsAt(*scenario, net.numBuses(), 0.0));
  const CutCheck after = checkCuts(net, inputsAt(*scenario, net.numBuses(), 1.0));
  CHECK_FALSE(before.equilibrium_excluded);
  CHECK(before.loadability == Approx(2.0).epsilon(kTight));
  CHECK(after.equilibrium_excluded);
  CHECK(after.loadability == Approx(1.5 / 1.75).epsilon(kTight));
}

TEST_CASE("cuts: two infinite buses act as one grid node", "[cuts]") {
  // grid A -(C=1)- 2 -(C=10)- 3 -(C=10)- grid B, P0_L,2 = 1: a = (1, -1, 0, 0), the first infinite bus
  // absorbing. The grids exchange power freely, so the cut {A} | {2, 3, B} (ratio 1/1) is not a
  // constraint; with A and B merged every cut around bus 2 crosses C = 1 + 10: lambda* = 11.
  Bus grid_a = droopInverter("A", 1.0);
  grid_a.kind = BusKind::Infinite;
  Bus grid_b = grid_a;
  grid_b.id = "B";
  const Network net("two grids", {grid_a, droopInverter("2", 1.0), droopInverter("3", 1.0), grid_b},
                    {tie(0, 1, 1.0, "A-2"), tie(1, 2, 10.0, "2-3"), tie(2, 3, 10.0, "3-B")});
  const CutCheck check = checkCuts(net, {{0, 0, 0, 0}, {0, 1, 0, 0}});
  REQUIRE(check.finite_inputs);
  CHECK(check.injections == std::vector<double>{1, -1, 0, 0});
  CHECK_FALSE(check.equilibrium_excluded);
  CHECK(check.loadability == Approx(11.0).epsilon(kTight));
  REQUIRE(check.critical_cut.has_value());
  CHECK(check.critical_cut->imbalance == Approx(1.0).epsilon(kTight));
  CHECK(check.critical_cut->capacity == Approx(11.0).epsilon(kTight));
}

TEST_CASE("cuts: lambda* separates routable from unroutable scalings of the inputs", "[cuts]") {
  // a is linear in (P_Ref, P0_L) (dw_COM is too), so scaling the inputs by s scales a by s and the
  // verdict must flip at s = lambda*.
  const Network net = cedplan::testing::sixBusMeshed();
  const Injections base{{0.9, -0.4, 0.7, 0, 0, 0}, {0.1, 0.2, 0.0, 1.6, 0.3, 1.2}};
  const CutCheck check = checkCuts(net, base);
  REQUIRE(check.finite_inputs);
  REQUIRE(std::isfinite(check.loadability));
  CHECK_FALSE(check.exact);
  const auto scaled = [&](double s) {
    Injections out = base;
    for (double& x : out.pref) x *= s;
    for (double& x : out.pload) x *= s;
    return checkCuts(net, out);
  };
  const double lambda = check.loadability;
  CHECK_FALSE(scaled(lambda * (1 - 1e-6)).equilibrium_excluded);
  CHECK(scaled(lambda * (1 + 1e-6)).equilibrium_excluded);
  CHECK(scaled(2.0).loadability == Approx(lambda / 2.0).epsilon(kTight));
}

TEST_CASE("cuts: inputs it cannot judge are flagged, not answered", "[cuts]") {
  const Network net = twoBus();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto unusable = [](const CutCheck& check) {
    return !check.finite_inputs && std::isnan(check.loadability) && std::isnan(check.max_excess) &&
           std::isnan(check.delta_omega_com) && check.injections.empty() && !check.critical_cut &&
           !check.equilibrium_excluded;
  };
  CHECK(unusable(checkCuts(net, {{3, 0}, {nan, 0}})));
  CHECK(unusable(checkCuts(net, {{kInf, 0}, {0, 0}})));
  CHECK(unusable(checkCuts(net, {{3, 0, 0}, {0, 0}})));  // wrong size
  CHECK(checkCuts(net, {{3, 0}, {0, 0}}).finite_inputs);
}

TEST_CASE("cuts: max-flow agrees with enumerating every cut on random networks", "[cuts]") {
  constexpr int kCases = 400;
  constexpr double kScales[] = {1.0, 2.0, 3.0, 5.0};  // inputs beyond the box make some cases excluded
  int excluded = 0;
  int not_excluded = 0;
  int multi_bus_critical = 0;  // critical cut with both sides of >= 2 buses: found by Newton steps
  for (int c = 0; c < kCases; ++c) {
    const auto seed = static_cast<std::uint64_t>(1000 + c);
    std::mt19937_64 rng(seed);
    cedplan::testing::GeneratorOptions options;
    options.num_buses = 2 + static_cast<std::size_t>(c % 9);
    options.extra_lines = (c % 3 == 0) ? 0 : std::uniform_int_distribution<std::size_t>(1, options.num_buses)(rng);
    options.with_infinite_bus = (c % 4 == 1);
    options.network_bus_fraction = (c % 5 == 0) ? 0.5 : 0.2;
    const Network net = cedplan::testing::randomNetwork(options, seed);
    Injections inputs = cedplan::testing::randomInjections(net, rng);
    const double scale = kScales[(c / 3) % 4];
    for (double& x : inputs.pref) x *= scale;
    for (double& x : inputs.pload) x *= scale;

    INFO("case " << c << ", seed " << seed << ", N = " << net.numBuses() << ", L = " << net.numLines()
                 << ", scale " << scale);
    const CutCheck check = checkCuts(net, inputs);
    const cedplan::testing::BruteForceCuts oracle = cedplan::testing::bruteForceCuts(net, inputs);
    REQUIRE(check.finite_inputs);

    double positive_total = 0.0;
    for (std::size_t k = 0; k < net.numBuses(); ++k) {
      CHECK(check.injections[k] == Approx(oracle.injections[k]).epsilon(kTight).margin(kTight));
      positive_total += std::max(0.0, oracle.injections[k]);
    }
    CHECK(check.delta_omega_com == Approx(oracle.delta_omega_com).epsilon(kTight).margin(kTight));
    const double excess_margin = kOracle * std::max(1.0, positive_total);
    const bool oracle_excluded = oracle.max_excess > excess_margin;
    CHECK(check.equilibrium_excluded == oracle_excluded);
    CHECK(check.max_excess == Approx(std::max(0.0, oracle.max_excess)).epsilon(kOracle).margin(excess_margin));
    CHECK(check.exact == net.isRadial());
    (check.equilibrium_excluded ? excluded : not_excluded) += 1;

    if (oracle.min_ratio == kInf) {
      CHECK(check.loadability == kInf);
      CHECK_FALSE(check.critical_cut.has_value());
      continue;
    }
    CHECK(check.loadability == Approx(oracle.min_ratio).epsilon(kOracle));
    CHECK((check.loadability < 1.0) == check.equilibrium_excluded);
    REQUIRE(check.critical_cut.has_value());
    const CriticalCut& cut = *check.critical_cut;
    CHECK(std::is_sorted(cut.buses.begin(), cut.buses.end()));
    CHECK(cut.lines == cedplan::testing::crossingLines(net, cut.buses));
    CHECK(cut.imbalance > 0.0);
    CHECK(cut.imbalance == Approx(cedplan::testing::cutImbalance(oracle.injections, cut.buses)).epsilon(kOracle));
    CHECK(cut.capacity == Approx(cedplan::testing::cutCapacity(net, cut.buses)).epsilon(kOracle));
    CHECK(cut.capacity / cut.imbalance == Approx(check.loadability).epsilon(kOracle));
    if (cut.buses.size() >= 2 && cut.buses.size() + 2 <= net.numBuses()) ++multi_bus_critical;
  }
  WARN("random cases: " << kCases << ", excluded " << excluded << ", not excluded " << not_excluded
                        << ", multi-bus critical cuts " << multi_bus_critical);
  CHECK(excluded >= 80);
  CHECK(not_excluded >= 80);
  CHECK(multi_bus_critical >= 20);
}

TEST_CASE("cuts: a lossy radial network gets no exact claim (issue 11 item 9)", "[cuts]") {
  // Theorem 3.1's condition is sufficient on lossless trees only; one line with G > 0 is enough
  // to withdraw the claim, and the verdict itself (the lossless model's) is unchanged.
  const Network net = cedplan::testing::sixBusRadial();
  std::vector<Line> lines = net.lines();
  lines[lineId(net, "3-4").value()].conductance = 0.2;
  const Network lossy(net.name(), net.buses(), lines, net.scenarios());
  CHECK(net.isLossless());
  CHECK_FALSE(lossy.isLossless());
  const Injections inputs{{1, 1, 0, 0, 1, 1}, {0, 0, 0.25, 2.75, 0.5, 0.5}};
  const CutCheck lossless_check = checkCuts(net, inputs);
  const CutCheck lossy_check = checkCuts(lossy, inputs);
  CHECK(lossless_check.exact);
  CHECK_FALSE(lossy_check.exact);
  CHECK(lossy_check.equilibrium_excluded == lossless_check.equilibrium_excluded);
  CHECK(lossy_check.loadability == lossless_check.loadability);
}
