#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

Network twoBus(double b) {
  Bus inv;
  inv.kind = BusKind::Inverter;
  inv.droop_gain = 0.5;    // D = 2 + 0.1
  inv.load_damping = 0.1;
  inv.pg_min = -5;
  inv.pg_max = 5;
  inv.pl_max = 5;
  Bus a = inv, c = inv;
  a.id = "a";
  c.id = "b";
  c.droop_gain = 0.25;     // D = 4 + 0.1
  Line line;
  line.id = "a-b";
  line.from = BusIndex{0};
  line.to = BusIndex{1};
  line.susceptance = b;
  line.pmax = 0.9 * b;
  return Network("two-bus", {a, c}, {line});
}

Injections inputs(std::vector<double> pref, std::vector<double> pload) { return {std::move(pref), std::move(pload)}; }

}  // namespace

TEST_CASE("Equilibrium of two buses matches the closed form", "[equilibrium]") {
  // a = (1.5, -0.3): omega = 1.2 / (2.1 + 4.1), and bus a: B sin(theta) = 1.5 - 2.1 omega.
  const Network net = twoBus(2.0);
  const Equilibrium eq = findEquilibrium(net, {}, inputs({1.5, 0.0}, {0.0, 0.3}));
  REQUIRE(eq.converged());
  const double omega = 1.2 / 6.2;
  CHECK(eq.frequency == Approx(omega).epsilon(1e-12));
  CHECK(eq.angles[0] == 0.0);
  CHECK(eq.angles[0] - eq.angles[1] == Approx(std::asin((1.5 - 2.1 * omega) / 2.0)).epsilon(1e-12));
  CHECK(eq.residual < 1e-11);
}

TEST_CASE("Equilibrium of grid-tied3 with CED at bus 2 matches the closed form of eq. (138)", "[equilibrium]") {
  // After the last step of table-6.6 (P_Ref,1 = 1, P0_L,3 = 6) bus 2 must draw 5 from the grid:
  // gamma(x) x = 5 with x = |P(2,4)| on the ramp: k x^2 + (1 - 2.8 k) x - 5 = 0, k = (gmax-1)/0.7.
  const Network net = gridTied3();
  const double gmax = 1.1 * 19.0 / 3.5;
  const ControlConfiguration ced{{cedAt(net, "2", "2-4", gmax, 0.2)}};
  const Injections after = inputsAt(net.scenarios()[0], net.numBuses(), 30.0);
  const Equilibrium eq = findEquilibrium(net, ced, after);
  REQUIRE(eq.converged());
  const double k = (gmax - 1.0) / 0.7;
  const double x = (-(1.0 - 2.8 * k) + std::sqrt((1.0 - 2.8 * k) * (1.0 - 2.8 * k) + 20.0 * k)) / (2.0 * k);
  CHECK(eq.frequency == 0.0);
  CHECK(4.0 * std::sin(eq.angles[1] - eq.angles[3]) == Approx(-x).epsilon(1e-10));
  CHECK(20.0 * std::sin(eq.angles[0] - eq.angles[1]) == Approx(1.0).epsilon(1e-10));
  CHECK(20.0 * std::sin(eq.angles[1] - eq.angles[2]) == Approx(6.0).epsilon(1e-10));
}

TEST_CASE("Equilibrium of six-bus radial with asymmetric CED matches the closed form", "[equilibrium]") {
  // Inputs after the step of load-shift-to-bus-4, CED at 3 on 3-4 (gmax 9.9, eps 0.2): with
  // p = P(3,4) on the ramp, gamma(p) p + p = 3.5, i.e. 44.5 p^2 - 33.6 p - 3.5 = 0, and the
  // common frequency is (p - 1.75) / (3 D).
  const Network net = sixBusRadial();
  const ControlConfiguration ced{{cedAt(net, "3", "3-4", 9.9, 0.2)}};
  const Equilibrium eq = findEquilibrium(net, ced, inputsAt(net.scenarios()[0], net.numBuses(), 2.0));
  REQUIRE(eq.converged());
  const double p = (33.6 + std::sqrt(33.6 * 33.6 + 4.0 * 44.5 * 3.5)) / (2.0 * 44.5);
  const double d = 10.0 / std::numbers::pi + 0.001;
  CHECK(1.5 * std::sin(eq.angles[2] - eq.angles[3]) == Approx(p).epsilon(1e-10));
  CHECK(eq.frequency == Approx((p - 1.75) / (3.0 * d)).epsilon(1e-10));
}

TEST_CASE("No equilibrium where Theorem 3.1 excludes one: six-bus radial after the load shift", "[equilibrium]") {
  const Network net = sixBusRadial();
  const Equilibrium eq = findEquilibrium(net, {}, inputsAt(net.scenarios()[0], net.numBuses(), 2.0));
  CHECK(eq.status == EquilibriumStatus::NoConvergence);
  CHECK(eq.residual > 1e-3);  // the mismatch stays visible: never a silent number
  CHECK_FALSE(eq.message.empty());
}

TEST_CASE("Equilibrium status names", "[equilibrium]") {
  CHECK(std::string(toString(EquilibriumStatus::Converged)) == "converged");
  CHECK(std::string(toString(EquilibriumStatus::OutsidePrincipalRegion)) == "outside_principal_region");
}
