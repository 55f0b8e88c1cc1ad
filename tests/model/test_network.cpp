#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using cedplan::testing::busId;
using cedplan::testing::lineId;

TEST_CASE("incidence lists follow line order and name the other end", "[model]") {
  const Network net = cedplan::testing::sixBusRadial();
  const auto at3 = net.incident(busId(net, "3"));
  REQUIRE(at3.size() == 3);
  CHECK(at3[0].line == lineId(net, "1-3"));
  CHECK(at3[0].neighbor == busId(net, "1"));
  CHECK(at3[2].line == lineId(net, "3-4"));
  CHECK(at3[2].neighbor == busId(net, "4"));
  CHECK(net.otherEnd(lineId(net, "3-4"), busId(net, "4")) == busId(net, "3"));
  CHECK(net.isRadial());
  CHECK_FALSE(cedplan::testing::sixBusMeshed().isRadial());
}

TEST_CASE("capacity is B*V*V and damping is 1/R + D'", "[model]") {
  const Network net = cedplan::testing::sixBusRadial();
  CHECK(net.capacity(lineId(net, "3-4")) == Approx(1.5).epsilon(1e-15));
  // D_3 = 10/pi + 0.001 (SPEC §8)
  CHECK(damping(net.bus(busId(net, "3"))) == Approx(10.0 / std::numbers::pi + 0.001).epsilon(1e-14));
  const Network grid = cedplan::testing::gridTied3();
  CHECK(std::isinf(damping(grid.bus(busId(grid, "4")))));
  CHECK(inverseDamping(grid.bus(busId(grid, "4"))) == 0.0);
  CHECK(damping(grid.bus(busId(grid, "3"))) == Approx(0.001).epsilon(1e-15));
  CHECK(grid.infiniteBus() == busId(grid, "4"));
}

TEST_CASE("KeyLineSet behaves as a set over line indices, beyond one word", "[model]") {
  KeyLineSet s(130);
  CHECK(s.empty());
  s.insert(LineIndex{0});
  s.insert(LineIndex{64});
  s.insert(LineIndex{129});
  CHECK(s.size() == 3);
  CHECK(s.contains(LineIndex{64}));
  CHECK_FALSE(s.contains(LineIndex{63}));
  s.erase(LineIndex{64});
  CHECK(s.size() == 2);
  CHECK(s.lines() == std::vector<LineIndex>{LineIndex{0}, LineIndex{129}});
  CHECK(s.isSubsetOf(KeyLineSet::all(130)));
  CHECK_FALSE(KeyLineSet::all(130).isSubsetOf(s));
  KeyLineSet t(130);
  t.insert(LineIndex{129});
  t.insert(LineIndex{0});
  CHECK(s == t);
  CHECK(std::hash<KeyLineSet>{}(s) == std::hash<KeyLineSet>{}(t));
}

TEST_CASE("inputsAt applies steps up to and including t", "[model]") {
  const Network net = cedplan::testing::gridTied3();
  const Scenario& s = net.scenarios().front();
  const auto bus1 = busId(net, "1").value();
  const auto bus3 = busId(net, "3").value();
  CHECK(inputsAt(s, net.numBuses(), 4.99).pref[bus1] == 0.0);
  CHECK(inputsAt(s, net.numBuses(), 5.0).pref[bus1] == 1.0);
  CHECK(inputsAt(s, net.numBuses(), 20.0).pload[bus3] == 1.0);
  CHECK(inputsAt(s, net.numBuses(), 35.0).pload[bus3] == 6.0);
  CHECK(inputsAt(s, net.numBuses(), 35.0).pref[bus1] == 1.0);
}

TEST_CASE("initialInputs is the inputs before any step, also before one at t = 0", "[model]") {
  const Network grid = cedplan::testing::gridTied3();
  Scenario s = grid.scenarios().front();  // initial pref {1: 0, 2: 0}; steps at 5, 15, 25 s
  s.steps.insert(s.steps.begin(), ScenarioStep{0.0, {{{busId(grid, "1"), 0.5}}, {}}});
  const auto bus1 = busId(grid, "1").value();
  CHECK(initialInputs(s, grid.numBuses()).pref[bus1] == 0.0);
  CHECK(inputsAt(s, grid.numBuses(), 0.0).pref[bus1] == 0.5);  // in force from t = 0 on
  CHECK(inputsAt(s, grid.numBuses(), 4.99).pref[bus1] == 0.5);
  CHECK(inputsAt(s, grid.numBuses(), 5.0).pref[bus1] == 1.0);
}
