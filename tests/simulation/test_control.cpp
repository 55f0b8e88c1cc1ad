#include <catch2/catch.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/model/bounded_gain.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

TEST_CASE("boundedGain follows the ramp of eq. (138)", "[control]") {
  // pmax = 1, gamma_max = 9.9, epsilon = 0.2: ramp from |P| = 0.8 to 1.0, slope 8.9 / 0.2 = 44.5.
  CHECK(boundedGain(0.0, 1.0, 9.9, 0.2) == 1.0);
  CHECK(boundedGain(0.8, 1.0, 9.9, 0.2) == Approx(1.0).margin(1e-14));
  CHECK(boundedGain(0.85, 1.0, 9.9, 0.2) == Approx(1.0 + 8.9 * 0.25).epsilon(1e-14));
  CHECK(boundedGain(0.9, 1.0, 9.9, 0.2) == Approx(5.45).epsilon(1e-14));
  CHECK(boundedGain(1.0, 1.0, 9.9, 0.2) == 9.9);
  CHECK(boundedGain(1.7, 1.0, 9.9, 0.2) == 9.9);
  // pmax = 3.5, epsilon = 0.2: ramp from 2.8; half way (3.15) gives (1 + gamma_max) / 2.
  const double gamma_max = 1.1 * 19.0 / 3.5;
  CHECK(boundedGain(3.15, 3.5, gamma_max, 0.2) == Approx((1.0 + gamma_max) / 2.0).epsilon(1e-14));
  CHECK(boundedGainSlope(0.5, 1.0, 9.9, 0.2) == 0.0);
  CHECK(boundedGainSlope(0.9, 1.0, 9.9, 0.2) == Approx(44.5).epsilon(1e-14));
  CHECK(boundedGainSlope(1.2, 1.0, 9.9, 0.2) == 0.0);
}

TEST_CASE("controlFromDesign copies each CED inverter's assignment and gain", "[control]") {
  const Network net = sixBusRadial();
  Design design;
  CedDesign ced;
  ced.assignment.bus = busId(net, "3");
  ced.assignment.line = lineId(net, "3-4");
  ced.assignment.partner = busId(net, "4");
  ced.gamma_max = 9.9;
  ced.epsilon = 0.2;
  design.ced.push_back(ced);
  const ControlConfiguration control = controlFromDesign(design);
  REQUIRE(control.ced.size() == 1);
  CHECK(control.ced[0].bus == busId(net, "3"));
  CHECK(control.ced[0].line == lineId(net, "3-4"));
  CHECK(control.ced[0].gamma_max == 9.9);
  CHECK(control.ced[0].epsilon == 0.2);
  CHECK(controlProblems(net, control).empty());
}

TEST_CASE("controlProblems names every defect of a configuration", "[control]") {
  const Network grid = gridTied3();
  CHECK(controlProblems(grid, {{cedAt(grid, "2", "2-4", 5.97, 0.2)}}).empty());
  CHECK(controlProblems(grid, {{cedAt(grid, "1", "2-4", 5.97, 0.2)}}).size() == 1);  // not an end
  CHECK(controlProblems(grid, {{cedAt(grid, "3", "2-3", 5.97, 0.2)}}).size() == 1);  // network bus
  CHECK(controlProblems(grid, {{cedAt(grid, "2", "2-4", 0.5, 0.2)}}).size() == 1);   // gamma_max < 1
  CHECK(controlProblems(grid, {{cedAt(grid, "2", "2-4", 2.0, 1.0)}}).size() == 1);   // epsilon
  CHECK(controlProblems(grid, {{cedAt(grid, "2", "2-4", 2.0, 0.2), cedAt(grid, "2", "1-2", 2.0, 0.2)}}).size() == 1);
  const auto out_of_range = controlProblems(grid, {{{BusIndex{9}, LineIndex{9}, 2.0, 0.2}}});
  CHECK(out_of_range.size() == 2);
}
