// checkNetwork: the semantic rules of SPEC §2/§3/§10, and checkScenarioRanges: scenario inputs
// inside the expected operating range (SPEC §3), on networks built in code.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "cedplan/model/scenario_range.hpp"
#include "cedplan/model/validation.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

namespace {

using cedplan::Bus;
using cedplan::BusIndex;
using cedplan::ElementRef;
using cedplan::Line;
using cedplan::ModelProblem;
using cedplan::Network;
using cedplan::Scenario;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Parts {
  std::vector<Bus> buses;
  std::vector<Line> lines;
  std::vector<Scenario> scenarios;
};

// A copy of `base` with `edit` applied to its parts.
Network edited(const Network& base, const std::function<void(Parts&)>& edit) {
  Parts parts{base.buses(), base.lines(), base.scenarios()};
  edit(parts);
  return Network(base.name(), std::move(parts.buses), std::move(parts.lines), std::move(parts.scenarios));
}

// The single problem found; fails the test otherwise.
ModelProblem onlyProblem(const Network& network) {
  const std::vector<ModelProblem> problems = cedplan::checkNetwork(network);
  for (const ModelProblem& p : problems) UNSCOPED_INFO(p.key << ": " << p.what << " -- " << p.expected);
  REQUIRE(problems.size() == 1);
  return problems.front();
}

void requireProblem(const ModelProblem& p, ElementRef::Kind kind, std::size_t index, const std::string& key,
                    const std::string& text) {
  INFO(p.what << " / " << p.expected);
  CHECK(p.element.kind == kind);
  if (kind != ElementRef::Kind::Network) CHECK(p.element.index == index);
  CHECK(p.key == key);
  CHECK((p.what + " " + p.expected).find(text) != std::string::npos);
}

Line makeLine(std::size_t from, std::size_t to, double b, double pmax, const std::string& id) {
  Line line;
  line.from = BusIndex{from};
  line.to = BusIndex{to};
  line.susceptance = b;
  line.pmax = pmax;
  line.id = id;
  return line;
}

}  // namespace

TEST_CASE("checkNetwork accepts the four SPEC example networks", "[model][validation]") {
  for (const Network& network : {cedplan::testing::sixBusRadial(), cedplan::testing::gridTied3(),
                                 cedplan::testing::star6(), cedplan::testing::sixBusMeshed()}) {
    INFO(network.name());
    CHECK(cedplan::checkNetwork(network).empty());
  }
}

TEST_CASE("checkNetwork accepts generated networks (the generator's contract)", "[model][validation]") {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    cedplan::testing::GeneratorOptions options;
    options.num_buses = 3 + seed % 8;
    options.extra_lines = seed % 3;
    options.with_infinite_bus = seed % 2 == 0;
    INFO("seed " << seed);
    CHECK(cedplan::checkNetwork(cedplan::testing::randomNetwork(options, seed)).empty());
  }
}

TEST_CASE("bus rules: R > 0, D_load > 0 at network buses, ordered ranges, pl_max >= 0, V > 0",
          "[model][validation]") {
  const Network radial = cedplan::testing::sixBusRadial();
  const Network star = cedplan::testing::star6();
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[1].droop_gain = -0.3; })), ElementRef::Kind::Bus, 1,
                 "R", "R > 0");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[1].droop_gain = 0.0; })), ElementRef::Kind::Bus, 1,
                 "R", "not positive");
  requireProblem(onlyProblem(edited(star, [](Parts& p) { p.buses[0].load_damping = 0.0; })), ElementRef::Kind::Bus, 0,
                 "D_load", "D_load > 0 at a network bus");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[2].load_damping = -1e-3; })), ElementRef::Kind::Bus,
                 2, "D_load", "D_load >= 0");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[0].pg_min = 2.0; })), ElementRef::Kind::Bus, 0,
                 "pg_min", "pg_min <= pg_max");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[4].pl_max = -1.0; })), ElementRef::Kind::Bus, 4,
                 "pl_max", "pl_max >= 0");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[4].pl_max = kNaN; })), ElementRef::Kind::Bus, 4,
                 "pl_max", "pl_max >= 0");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[0].pg_max = kInf; })), ElementRef::Kind::Bus, 0,
                 "pg_max", "not a finite number");
  // V <= 0 at bus 1 (index 0): only the bus is reported, not the capacity of its line.
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[0].voltage = -1.0; })), ElementRef::Kind::Bus, 0,
                 "V", "V > 0");
}

TEST_CASE("infinite buses: unbounded generation is fine, a second one is unsupported", "[model][validation]") {
  const Network grid = cedplan::testing::gridTied3();
  CHECK(cedplan::checkNetwork(grid).empty());  // bus 4 has pg_min = -inf, pg_max = +inf
  requireProblem(onlyProblem(edited(grid, [](Parts& p) {
                   p.buses[0].kind = cedplan::BusKind::Infinite;
                   p.buses[0].pg_min = -kInf;
                   p.buses[0].pg_max = kInf;
                 })),
                 ElementRef::Kind::Bus, 3, "kind", "at most one infinite bus");
}

TEST_CASE("line rules: 0 < pmax < B*V*V (Lemma 3.4) with the capacity named, B > 0, G >= 0", "[model][validation]") {
  const Network radial = cedplan::testing::sixBusRadial();
  const ModelProblem at_capacity = onlyProblem(edited(radial, [](Parts& p) { p.lines[2].pmax = 1.5; }));
  requireProblem(at_capacity, ElementRef::Kind::Line, 2, "pmax", "C = B*V_from*V_to = 1.5");
  // V = 0.5 at bus 3: C = 2 * 0.5 = 1 for lines 1-3 and 2-3 (pmax 1.5), C = 0.75 for 3-4 (pmax 1).
  const std::vector<ModelProblem> low_voltage =
      cedplan::checkNetwork(edited(radial, [](Parts& p) { p.buses[2].voltage = 0.5; }));
  REQUIRE(low_voltage.size() == 3);
  requireProblem(low_voltage[2], ElementRef::Kind::Line, 2, "pmax", "C = B*V_from*V_to = 0.75");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.lines[0].pmax = 0.0; })), ElementRef::Kind::Line, 0,
                 "pmax", "not positive");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.lines[0].pmax = kNaN; })), ElementRef::Kind::Line, 0,
                 "pmax", "not positive");
  const std::vector<ModelProblem> bad_b =
      cedplan::checkNetwork(edited(radial, [](Parts& p) { p.lines[1].susceptance = -2.0; }));
  REQUIRE(bad_b.size() == 1);  // no capacity message from a negative B
  requireProblem(bad_b[0], ElementRef::Kind::Line, 1, "B", "B > 0");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.lines[1].conductance = -0.1; })), ElementRef::Kind::Line,
                 1, "G", "G >= 0");
}

TEST_CASE("topology rules: unique ids, no self-loops, no parallel lines, connected", "[model][validation]") {
  const Network radial = cedplan::testing::sixBusRadial();
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.buses[5].id = "5"; })), ElementRef::Kind::Bus, 5, "id",
                 "duplicate bus id '5'");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.lines[4].id = "4-5"; })), ElementRef::Kind::Line, 4, "id",
                 "duplicate line id '4-5'");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.lines.push_back(makeLine(2, 2, 1.0, 0.5, "loop")); })),
                 ElementRef::Kind::Line, 5, "to", "to itself");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.lines.push_back(makeLine(3, 2, 1.0, 0.5, "4-3")); })),
                 ElementRef::Kind::Line, 5, "to", "as line '3-4'");
  const ModelProblem split = onlyProblem(edited(radial, [](Parts& p) { p.lines.erase(p.lines.begin() + 2); }));
  requireProblem(split, ElementRef::Kind::Network, 0, "lines", "buses '4', '5', '6' cannot be reached from bus '1'");
}

TEST_CASE("scenario rules: duration > 0, steps inside [0, duration] and in order", "[model][validation]") {
  const Network radial = cedplan::testing::sixBusRadial();
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.scenarios[0].duration = 0.0; })),
                 ElementRef::Kind::Scenario, 0, "duration", "duration > 0");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.scenarios[0].steps[0].at = 41.0; })),
                 ElementRef::Kind::Scenario, 0, "steps[0].at", "outside [0, 40] s");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) {
                   p.scenarios[0].steps.push_back({0.5, {}});
                 })),
                 ElementRef::Kind::Scenario, 0, "steps[1].at", "non-decreasing");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.scenarios[0].initial.pref[0].second = kInf; })),
                 ElementRef::Kind::Scenario, 0, "initial.pref", "not a finite number");
  requireProblem(onlyProblem(edited(radial, [](Parts& p) { p.scenarios.push_back(p.scenarios[0]); })),
                 ElementRef::Kind::Scenario, 1, "name", "duplicate scenario name");
}

TEST_CASE("checkNetwork reports every problem, not only the first", "[model][validation]") {
  const Network broken = edited(cedplan::testing::sixBusRadial(), [](Parts& p) {
    p.buses[0].droop_gain = -1.0;
    p.lines[2].pmax = 5.0;
    p.scenarios[0].duration = -1.0;
  });
  CHECK(cedplan::checkNetwork(broken).size() == 3);
}

// SPEC §3: the six-bus radial example's ranges are P_Ref in [0, 1] at buses 1, 2, 5, 6 and
// [-1, 1] at 3, 4; P0_L in [0, 1] at 1, 2, 5, 6 and [0, 4] at 3, 4 (examples/six_bus_radial.yaml).
TEST_CASE("checkScenarioRanges: a set-point or load outside its bus's range, initial or in a step",
          "[model][validation]") {
  const Network radial = cedplan::testing::sixBusRadial();
  CHECK(cedplan::checkScenarioRanges(radial).empty());
  CHECK(cedplan::checkNetwork(radial).empty());

  const auto only = [](const Network& network) {
    CHECK(cedplan::checkNetwork(network).empty());  // a range problem is not a checkNetwork problem
    const std::vector<ModelProblem> problems = cedplan::checkScenarioRanges(network);
    for (const ModelProblem& p : problems) UNSCOPED_INFO(p.key << ": " << p.what << " -- " << p.expected);
    REQUIRE(problems.size() == 1);
    return problems.front();
  };
  // initial.pref = {1: 1.0, 2: 1.0, 3: 0.0, 4: 0.0, 5: 1.0, 6: 1.0} in file order.
  requireProblem(
      only(edited(radial, [](Parts& p) { p.scenarios[0].initial.pref[0].second = 1.8; })),
      ElementRef::Kind::Scenario, 0, "initial.pref.1",
      "scenario 'load-shift-to-bus-4': initial pref of bus '1' = 1.8 lies outside its range [0, 1]");
  requireProblem(only(edited(radial, [](Parts& p) { p.scenarios[0].initial.pref[2].second = -1.5; })),
                 ElementRef::Kind::Scenario, 0, "initial.pref.3",
                 "pref of bus '3' = -1.5 lies outside its range [-1, 1]");
  // initial.pload = {1: 0.0, 2: 0.0, 3: 1.25, 4: 1.75, 5: 0.5, 6: 0.5}
  requireProblem(only(edited(radial, [](Parts& p) { p.scenarios[0].initial.pload[3].second = 4.5; })),
                 ElementRef::Kind::Scenario, 0, "initial.pload.4",
                 "pload of bus '4' = 4.5 lies outside its range [0, 4]");
  requireProblem(only(edited(radial, [](Parts& p) { p.scenarios[0].initial.pload[4].second = -0.25; })),
                 ElementRef::Kind::Scenario, 0, "initial.pload.5", "0 <= pload <= pl_max");
  // the step at t = 1 s: pload {3: 0.25, 4: 2.75}
  const ModelProblem step =
      only(edited(radial, [](Parts& p) { p.scenarios[0].steps[0].change.pload[1].second = 4.25; }));
  requireProblem(step, ElementRef::Kind::Scenario, 0, "steps[0].pload.4",
                 "pload of bus '4' = 4.25 at step 1 (t = 1 s) lies outside its range [0, 4]");
  CHECK(step.expected == "0 <= pload <= pl_max at the bus (the expected operating range, SPEC §3)");
  requireProblem(
      only(edited(radial,
                  [](Parts& p) { p.scenarios[0].steps[0].change.pref.emplace_back(BusIndex{4}, 1.2); })),
      ElementRef::Kind::Scenario, 0, "steps[0].pref.5", "pref of bus '5' = 1.2 at step 1 (t = 1 s)");
  requireProblem(
      only(edited(radial,
                  [](Parts& p) { p.scenarios[0].steps[0].change.pref.emplace_back(BusIndex{5}, -0.1); })),
      ElementRef::Kind::Scenario, 0, "steps[0].pref.6", "pg_min <= pref <= pg_max");
}

TEST_CASE("checkScenarioRanges: values at the bounds pass, within a relative 1e-9", "[model][validation]") {
  const Network radial = cedplan::testing::sixBusRadial();
  const Network at_bounds = edited(radial, [](Parts& p) {
    p.scenarios[0].initial.pref = {
        {BusIndex{0}, 0.0}, {BusIndex{1}, 1.0}, {BusIndex{2}, -1.0}, {BusIndex{3}, 1.0}};
    p.scenarios[0].initial.pload = {{BusIndex{0}, 0.0}, {BusIndex{2}, 4.0}, {BusIndex{4}, 1.0}};
    // 4 (1 + 0.5e-9): inside the slack 1e-9 * 4; 1 + 0.5e-9 and -0.5e-9: inside the slack 1e-9 * 1
    p.scenarios[0].steps[0].change.pload = {{BusIndex{3}, 4.0 * (1.0 + 0.5e-9)}, {BusIndex{5}, -0.5e-9}};
    p.scenarios[0].steps[0].change.pref = {{BusIndex{4}, 1.0 + 0.5e-9}};
  });
  CHECK(cedplan::checkScenarioRanges(at_bounds).empty());
  // Beyond the slack: 4 (1 + 2e-9) > 4 + 4e-9.
  const Network beyond = edited(radial, [](Parts& p) {
    p.scenarios[0].steps[0].change.pload = {{BusIndex{3}, 4.0 * (1.0 + 2e-9)}};
  });
  CHECK(cedplan::checkScenarioRanges(beyond).size() == 1);
}

TEST_CASE("checkScenarioRanges: an initial value not named is 0, outside a range that excludes 0",
          "[model][validation]") {
  // Bus 3 of grid_tied3 becomes a constant source of 0.4 p.u. (pg_min = pg_max = 0.4): the
  // scenario does not name its pref, so P_Ref = 0 there.
  const Network grid = cedplan::testing::gridTied3();
  const Network source = edited(grid, [](Parts& p) {
    p.buses[2].pg_min = 0.4;
    p.buses[2].pg_max = 0.4;
  });
  const std::vector<ModelProblem> problems = cedplan::checkScenarioRanges(source);
  REQUIRE(problems.size() == 1);
  requireProblem(problems.front(), ElementRef::Kind::Scenario, 0, "initial.pref.3",
                 "initial pref of bus '3' = 0 (not named, so 0) lies outside its range [0.4, 0.4]");
  const std::vector<cedplan::OutsideRangeInput> inputs =
      cedplan::inputsOutsideRange(source, source.scenarios()[0]);
  REQUIRE(inputs.size() == 1);
  CHECK_FALSE(inputs[0].named);
  CHECK_FALSE(inputs[0].step.has_value());
  // Named at 0.4, it passes.
  CHECK(cedplan::checkScenarioRanges(edited(source, [](Parts& p) {
          p.scenarios[0].initial.pref.emplace_back(BusIndex{2}, 0.4);
        })).empty());
}

TEST_CASE("checkScenarioRanges: the infinite bus takes any set-point, its load stays in [0, pl_max]",
          "[model][validation]") {
  const Network grid = cedplan::testing::gridTied3();  // bus 4 infinite, pl_max 0
  CHECK(cedplan::checkScenarioRanges(edited(grid, [](Parts& p) {
          p.scenarios[0].initial.pref.emplace_back(BusIndex{3}, 250.0);
        })).empty());
  const std::vector<ModelProblem> load = cedplan::checkScenarioRanges(
      edited(grid, [](Parts& p) { p.scenarios[0].initial.pload.emplace_back(BusIndex{3}, 0.5); }));
  REQUIRE(load.size() == 1);
  CHECK(load.front().key == "initial.pload.4");
}

TEST_CASE("inputsOutsideRange lists each value with its step, time, range and bus, in scenario order",
          "[model][validation]") {
  const Network radial = edited(cedplan::testing::sixBusRadial(), [](Parts& p) {
    p.scenarios[0].steps[0].change.pload[0].second = 5.0;  // bus 3 at t = 1 s
    p.scenarios[0].initial.pref[1].second = 1.8;           // bus 2 initially
  });
  const std::vector<cedplan::OutsideRangeInput> inputs =
      cedplan::inputsOutsideRange(radial, radial.scenarios()[0]);
  REQUIRE(inputs.size() == 2);
  CHECK_FALSE(inputs[0].step.has_value());
  CHECK(inputs[0].input == cedplan::ScenarioInput::Pref);
  CHECK(inputs[0].bus == BusIndex{1});
  CHECK(inputs[0].value == 1.8);
  CHECK(inputs[0].range.min == 0.0);
  CHECK(inputs[0].range.max == 1.0);
  REQUIRE(inputs[1].step.has_value());
  CHECK(*inputs[1].step == 0);
  CHECK(inputs[1].at == 1.0);
  CHECK(inputs[1].input == cedplan::ScenarioInput::Pload);
  CHECK(inputs[1].bus == BusIndex{2});
  CHECK(inputs[1].range.max == 4.0);
}
