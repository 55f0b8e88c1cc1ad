#include <catch2/catch.hpp>
#include <string>

#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;
using namespace cedplan::testing;

TEST_CASE("Non-positive tolerances are rejected with the key, value and rule", "[failure]") {
  SimulationOptions bad;
  bad.rtol = -0.001;
  bad.atol = 0.0;
  const auto problems = optionProblems(bad);
  REQUIRE(problems.size() == 2);
  CHECK(problems[0].message() == "rtol = -0.001: must satisfy 0 < rtol < inf");
  CHECK(problems[1].message() == "atol = 0: must satisfy 0 < atol < inf");
  const Network net = sixBusRadial();
  const SimulationResult r = simulate(net, {}, net.scenarios()[0], bad);
  CHECK(r.status == SimulationStatus::InvalidInput);
  CHECK(r.message.find("rtol = -0.001") != std::string::npos);
  CHECK(optionProblems(SimulationOptions{}).empty());
}

TEST_CASE("Inputs without an equilibrium give no_initial_equilibrium", "[failure]") {
  const Network net = sixBusRadial();
  // Start the scenario in its post-step inputs: Theorem 3.1 excludes an equilibrium.
  Scenario s = net.scenarios()[0];
  s.initial = allInputs(inputsAt(s, net.numBuses(), 2.0));
  s.steps.clear();
  const SimulationResult r = simulate(net, {}, s, SimulationOptions{});
  CHECK(r.status == SimulationStatus::NoInitialEquilibrium);
  CHECK(std::string(toString(r.status)) == "no_initial_equilibrium");
  REQUIRE(r.initial_equilibrium.has_value());
  CHECK_FALSE(r.initial_equilibrium->converged());
  CHECK(r.message.find("Theorem 3.1 excludes an equilibrium") != std::string::npos);
  // With CED at bus 3 the same inputs do have a steady state.
  CHECK(simulate(net, {{cedAt(net, "3", "3-4", 9.9, 0.2)}}, s, SimulationOptions{}).status == SimulationStatus::Ok);
}

TEST_CASE("Invalid configuration or initial angles are reported, not thrown", "[failure]") {
  const Network net = gridTied3();
  const SimulationResult bad_control =
      simulate(net, {{cedAt(net, "3", "2-3", 2.0, 0.2)}}, net.scenarios()[0], SimulationOptions{});
  CHECK(bad_control.status == SimulationStatus::InvalidInput);
  CHECK(bad_control.message.find("a CED bus is an inverter") != std::string::npos);
  const std::vector<double> two_angles{0.0, 0.0};
  const SimulationResult bad_angles = simulateFrom(net, {}, net.scenarios()[0], two_angles, SimulationOptions{});
  CHECK(bad_angles.status == SimulationStatus::InvalidInput);
  CHECK(bad_angles.message.find("one finite angle per bus") != std::string::npos);
}

TEST_CASE("Exhausting the step budget is an integrator failure naming the time", "[failure]") {
  const Network net = gridTied3();
  SimulationOptions options;
  options.max_steps = 20;
  const SimulationResult r = simulate(net, {}, net.scenarios()[0], options);
  CHECK(r.status == SimulationStatus::IntegratorFailure);
  CHECK(r.message.find("sim.max_steps = 20") != std::string::npos);
  CHECK(r.end_time < 35.0);
  // CVODE's counters restart at every CVodeReInit; the reported total is still the step count.
  CHECK(r.stats.steps == 20);
  CHECK(r.stats.restarts >= 1);
}
