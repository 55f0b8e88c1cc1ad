// Numerical guards (issue 5, item 4): non-finite values, CVODE failures, Newton
// non-convergence and empty or unbounded LPs each end as a named status or a flagged result,
// never as a plain number that could be mistaken for an answer.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "cedplan/report/outcome_text.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/simulation_report.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "cedplan/simulation/verification.hpp"
#include "support/example_networks.hpp"

using namespace cedplan;

namespace {

Network parsed(const std::string& text, OutsideRange outside_range = OutsideRange::Refuse) {
  LoadResult result = parseNetwork(text, "guards.yaml", {}, outside_range);
  if (!result.ok())
    for (const Diagnostic& d : std::get<std::vector<Diagnostic>>(result.value)) UNSCOPED_INFO(d.format());
  REQUIRE(result.ok());
  return std::get<Network>(std::move(result.value));
}

// A triangle of two inverters and a passive bus; `step` is the load at bus 3 after t = 1 s.
std::string triangle(const std::string& b, const std::string& pmax, const std::string& step) {
  return R"(cedplan: 1
name: guards
buses:
  - {id: 1, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 1.0}
  - {id: 2, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 1.0}
  - {id: 3, kind: network, D_load: 0.01, pl_max: 0.5}
lines:
  - {from: 1, to: 2, B: )" + b + ", pmax: " + pmax + R"(}
  - {from: 2, to: 3, B: )" + b + ", pmax: " + pmax + R"(}
  - {from: 1, to: 3, B: )" + b + ", pmax: " + pmax + R"(}
scenarios:
  - name: s
    duration: 10.0
    initial: {pref: {1: 0.5}, pload: {3: 0.25}}
    steps:
      - {at: 1.0, pload: {3: )" + step + R"(}}
)";
}

// Two inverters that can only consume: no point of the range balances (the LP is empty).
const std::string kConsumers = R"(cedplan: 1
name: consumers only
buses:
  - {id: a, kind: inverter, R: 0.3, pg_min: -1.0, pg_max: -0.5, pl_max: 1.0}
  - {id: b, kind: inverter, R: 0.3, pg_min: -1.0, pg_max: -0.5, pl_max: 1.0}
lines:
  - {from: a, to: b, B: 2.0, pmax: 1.0}
)";

}  // namespace

TEST_CASE("guards: a right-hand side that overflows is status non_finite, not synchronized", "[guards]") {
  // After t = 1 the passive bus 3 must absorb 1e308 p.u.: d(delta_3)/dt = -1e308 / D'_3 = -1e310.
  // The load lies far outside its range [0, 0.5]: loaded as --allow-outside-range would.
  const Network net = parsed(triangle("2.0", "1.5", "1.0e308"), OutsideRange::Allow);
  const SimulationResult r = simulate(net, {}, net.scenarios()[0], SimulationOptions{});
  CHECK(r.status == SimulationStatus::NonFinite);
  CHECK(std::string(toString(r.status)) == "non_finite");
  CHECK(r.message.find("t = 1") != std::string::npos);
  CHECK(r.end_time == Approx(1.0).margin(1e-12));
  CHECK_FALSE(r.synchronized);
  // The report carries the status; non-finite values appear as "inf" strings or raise
  // NumericalError, never as JSON numbers.
  const nlohmann::ordered_json doc = simulationReport(net, {}, net.scenarios()[0], r, "droop", false);
  CHECK(doc["status"] == "non_finite");
  CHECK(doc["synchronized"] == false);
  CHECK(toJsonText(doc).find("nan") == std::string::npos);
  for (const auto& bus : doc["buses"]) {
    INFO(bus.dump());
    CHECK((bus["final_pg"].is_number() || bus["final_pg"] == "inf" || bus["final_pg"] == "-inf"));
    // null only where SPEC §11 has no value: the expected P_G of a bus without droop.
    if (bus["expected_pg"].is_null()) CHECK(bus["kind"] != "inverter");
  }
}

TEST_CASE("guards: tolerances below machine precision are a CVODE failure naming the flag", "[guards]") {
  const Network net = testing::gridTied3();
  SimulationOptions options;
  options.rtol = 1e-300;
  options.atol = 1e-300;
  REQUIRE(optionProblems(options).empty());  // positive, so accepted up front
  const SimulationResult r = simulate(net, {}, net.scenarios()[0], options);
  CHECK(r.status == SimulationStatus::IntegratorFailure);
  CHECK(r.message.find("CV_TOO_MUCH_ACC") != std::string::npos);
  CHECK_FALSE(r.synchronized);
  CHECK(r.end_time < net.scenarios()[0].duration);
}

TEST_CASE("guards: failed simulations fail verification and are not counted as droop losses", "[guards]") {
  const Network net = testing::gridTied3();
  VerificationOptions options;
  options.samples = 2;
  options.stress = false;
  options.simulation.rtol = 1e-300;
  options.simulation.atol = 1e-300;
  const Verification v = verifyConfiguration(net, {}, options);
  REQUIRE(v.scenarios.size() == 3);  // the file's scenario and two samples
  CHECK(v.ced_failures == 3);        // a failed run never "holds"
  for (const ScenarioVerification& s : v.scenarios) {
    CHECK(s.ced.status == SimulationStatus::IntegratorFailure);
    CHECK_FALSE(s.cedHolds());
  }
  // Plain droop did not run either: that is a failure to simulate, not a loss of synchronism.
  CHECK(v.droop_losses == 0);
  CHECK(v.droop_failures == 3);
  CHECK(v.prediction_mismatches == 0);
}

TEST_CASE("guards: Newton without a solution says so and keeps the mismatch", "[guards]") {
  SECTION("Theorem 3.1 excludes an equilibrium") {
    const Network net = testing::sixBusRadial();
    const Equilibrium eq = findEquilibrium(net, {}, inputsAt(net.scenarios()[0], net.numBuses(), 2.0));
    CHECK(eq.status == EquilibriumStatus::NoConvergence);
    CHECK(std::string(toString(eq.status)) == "no_convergence");
    CHECK(std::isfinite(eq.residual));
    CHECK(eq.residual > 1e-3);
  }
  SECTION("susceptances near the largest double: no convergence, never a non-finite angle") {
    const Network net = parsed(triangle("1.0e308", "1.0e307", "0.25"));
    const Injections inputs = inputsAt(net.scenarios()[0], net.numBuses(), 0.0);
    const Equilibrium eq = findEquilibrium(net, {}, inputs);
    if (eq.converged()) {
      for (const double angle : eq.angles) CHECK(std::isfinite(angle));
      CHECK(std::isfinite(eq.frequency));
    } else {
      CHECK_FALSE(eq.message.empty());
      const SimulationResult r = simulate(net, {}, net.scenarios()[0], SimulationOptions{});
      CHECK(r.status == SimulationStatus::NoInitialEquilibrium);
      CHECK_FALSE(r.synchronized);
    }
  }
}

TEST_CASE("guards: an empty LP relaxation is status infeasible, with no bounds and no design", "[guards]") {
  const Network net = parsed(kConsumers);
  const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), BoundMethod::Lp);
  CHECK(fb.status == BoundsStatus::Infeasible);
  CHECK(fb.lines.empty());  // no numbers that could be read as bounds
  CHECK_FALSE(fb.satisficing);
  CHECK(fb.message.find("primal infeasible") != std::string::npos);
  const nlohmann::ordered_json doc = boundsReport(net, KeyLineSet(net.numLines()), BoundMethod::Lp, fb);
  CHECK(doc["status"] == "infeasible");
  CHECK(doc["lines"].empty());

  // Even with the key line given, the design is refused and says why.
  DesignOptions options;
  options.key = KeyLineSet(net.numLines());
  options.key->insert(LineIndex{0});
  const Design design = designConfiguration(net, options);
  CHECK_FALSE(design.valid);
  CHECK(design.bounds.status == BoundsStatus::Infeasible);
  CHECK_FALSE(designReason(net, design).empty());
}

TEST_CASE("guards: an unbounded LP direction is +-inf and not ok, never a large number", "[guards]") {
  // Without the |P| <= B*V*V rows a circulation around the key-free cycle 4-5-6 is unbounded.
  const Network net = testing::sixBusMeshed();
  const FlowBounds fb = boundLineFlows(net, KeyLineSet(net.numLines()), BoundOptions{BoundMethod::Lp, false});
  REQUIRE(fb.status == BoundsStatus::Ok);
  CHECK_FALSE(fb.satisficing);
  std::size_t unbounded = 0;
  for (const LineFlowBounds& line : fb.lines) {
    CHECK_FALSE(std::isnan(line.ub));
    CHECK_FALSE(std::isnan(line.lb));
    if (std::isinf(line.ub)) {
      ++unbounded;
      CHECK(line.ub > 0);
      CHECK(line.lb == -std::numeric_limits<double>::infinity());
      CHECK_FALSE(line.ok);
    } else {
      CHECK(line.ub < 1e6);  // the bounded lines carry real bounds (2 and -1 on 4-1, 4-2, 5-3)
    }
  }
  CHECK(unbounded == 3);
  const std::string text = toJsonText(boundsReport(net, KeyLineSet(net.numLines()), BoundMethod::Lp, fb));
  CHECK(text.find("\"ub\": \"inf\"") != std::string::npos);
  CHECK(text.find("\"lb\": \"-inf\"") != std::string::npos);
}

TEST_CASE("guards: NaN in any report value is a NumericalError naming the field", "[guards]") {
  try {
    (void)jsonNumber(std::numeric_limits<double>::quiet_NaN(), "gamma_max");
    FAIL("no NumericalError");
  } catch (const NumericalError& e) {
    CHECK(std::string(e.what()).find("gamma_max") != std::string::npos);
  }
  CHECK(jsonNumber(std::numeric_limits<double>::infinity(), "x") == "inf");
  CHECK(jsonNumber(-std::numeric_limits<double>::infinity(), "x") == "-inf");
}
