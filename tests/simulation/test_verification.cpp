// The main job's verification on every example with a valid design (issue: verification
// simulation): CED holds every scenario, and on radial networks plain droop loses
// synchronization exactly when Theorem 3.1 excludes an equilibrium.
#include <catch2/catch.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/simulation/verification.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

struct Example {
  const char* name;
  Network network;
};

std::vector<Example> designableExamples() {
  return {{"six_bus_radial", cedplan::testing::sixBusRadial()},
          {"grid_tied3", cedplan::testing::gridTied3()},
          {"star6", cedplan::testing::star6()}};
}

}  // namespace

TEST_CASE("designed configurations hold every scenario: no pmax exceeded by > 0.1 %, all synchronize",
          "[verification]") {
  for (const Example& ex : designableExamples()) {
    INFO(ex.name);
    const Design design = designConfiguration(ex.network, DesignOptions{});
    REQUIRE(design.valid);
    VerificationOptions options;
    options.samples = 50;
    const Verification v = verifyConfiguration(ex.network, controlFromDesign(design), options);
    CHECK(v.problems.empty());
    // file scenarios + 2 stress points per line (none unbounded here) + 50 samples
    CHECK(v.scenarios.size() == ex.network.scenarios().size() + 2 * ex.network.numLines() + 50);
    for (const ScenarioVerification& s : v.scenarios) {
      INFO(s.scenario.name << ": " << s.ced.message);
      CHECK(s.ced.status == SimulationStatus::Ok);
      CHECK(s.ced.synchronized);
      CHECK(s.ced_violations.empty());
      for (std::size_t l = 0; l < s.ced.lines.size(); ++l)
        CHECK(s.ced.lines[l].max_abs_flow <= ex.network.line(LineIndex{l}).pmax * 1.001);
    }
    CHECK(v.ced_failures == 0);
  }
}

TEST_CASE("radial examples: plain droop loses synchronization exactly when Theorem 3.1 says so",
          "[verification]") {
  std::size_t losses = 0, holds = 0;
  for (const Example& ex : designableExamples()) {
    INFO(ex.name);
    REQUIRE(ex.network.isRadial());
    VerificationOptions options;
    options.samples = 50;
    const Verification v = verifyConfiguration(ex.network, ControlConfiguration{}, options);
    for (const ScenarioVerification& s : v.scenarios) {
      INFO(s.scenario.name << ": droop " << toString(s.droop.status) << " " << s.droop.message
                           << ", loadability " << s.prediction.loadability);
      CHECK(s.prediction.exact);
      CHECK(s.prediction.equilibrium_excluded == !s.droop.synchronized);
      (s.droop.synchronized ? holds : losses) += 1;
    }
    CHECK(v.prediction_mismatches == 0);
  }
  // Both outcomes occur, so the agreement is not vacuous.
  CHECK(losses >= 3);
  CHECK(holds >= 50);
}

TEST_CASE("the slowest decay rate estimate matches the two-bus closed form", "[verification]") {
  // Two inverters, D = 1/R each (2 and 4), line B: linearized rate = B cos(theta) (1/D1 + 1/D2).
  const Network net = cedplan::testing::twoInverters(0.0, 2.0);
  Injections x{{0.6, 0.0}, {0.0, 0.6}};  // 0.6 p.u. from a to b: sin(theta) = 0.2
  const auto rate = slowestDecayRate(net, x);
  REQUIRE(rate.has_value());
  CHECK(*rate == Approx(3.0 * std::sqrt(1.0 - 0.04) * (0.5 + 0.25)).epsilon(1e-9));
}
