// Simulations 3.1-3.4 on the six-bus meshed network of Fig. 3.3 (tests/data/scenarios/
// six_bus_meshed_ch3.yaml: D' = 1.0 at the network buses, SPEC §12), each compared with the
// independent RK4 integration of reference_rk4.hpp. Readings where the text is silent (SPEC
// restates no inputs for these simulations): 3.1 a load step the network carries; 3.2 a step to
// inputs that Theorem 3.1 excludes across the cut {5-4, 6-4}; 3.3 inputs with an equilibrium,
// started with {3,5,6} 3 rad ahead of {1,2,4}; 3.4 inputs whose zero-frequency equilibrium has
// theta45 = 5pi/6, theta56 = pi/3, theta46 = -5pi/6 (winding number 1 around 4-5-6), started
// with bus 6 moved by 0.01 rad. "Regrouping" is read as: the groups that separate (the bus
// groups joined by the lines that did not slip) and their re-locking (resynchronized, turns).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "reference_comparison.hpp"
#include "reference_rk4.hpp"
#include "support/example_networks.hpp"
#include "support/json_schema.hpp"

using namespace cedplan;
using namespace cedplan::testing;
namespace ref = cedplan::testing::reference;

namespace {

constexpr double kPi = std::numbers::pi;
// Tolerances of the comparisons with the RK4 reference (dt = 1e-3 s, global error ~1e-9 here; the
// tool at rtol 1e-8, atol 1e-10): angles and frequencies at the end, line peaks (the tool locates
// peaks inside steps, RK4 samples every 1 ms), slip times (the tool locates the crossing of pi, or
// of pi/2 that starts the 1 s dwell, on its step's polynomial; RK4 sees it at its 1 ms samples).
constexpr double kAngleTol = 1e-5;      // rad
constexpr double kFrequencyTol = 1e-6;  // rad/s
constexpr double kPeakTol = 1e-4;       // relative
constexpr double kSlipTimeTol = 5e-3;   // s
constexpr double kDt = 1e-3;            // s

Network chapter3() { return loadNetwork(sourcePath("tests/data/scenarios/six_bus_meshed_ch3.yaml")); }

const Scenario& scenarioNamed(const Network& net, const std::string& name) {
  for (const Scenario& s : net.scenarios())
    if (s.name == name) return s;
  FAIL("no scenario " << name);
  throw;
}

std::vector<std::string> ids(const Network& net, const std::vector<BusIndex>& buses) {
  std::vector<std::string> out;
  for (const BusIndex b : buses) out.push_back(net.bus(b).id);
  return out;
}

std::vector<std::string> lineIds(const Network& net, const std::vector<LineIndex>& lines) {
  std::vector<std::string> out;
  for (const LineIndex l : lines) out.push_back(net.line(l).id);
  return out;
}

SimulationOptions judgedAtDuration() {
  SimulationOptions options;
  options.extend = false;  // compared at the scenario's end with the reference, which stops there
  return options;
}

// The reference run: from the given angles, or from the steady state of the initial inputs.
ref::Trace referenceRun(const Network& net, const Scenario& scenario) {
  const ref::Model model(net, {});
  const std::vector<ref::Piece> pieces = ref::pieces(net, scenario);
  std::vector<double> start(net.numBuses(), 0.0);
  if (scenario.state) {
    for (const auto& [b, v] : scenario.state->angles) start[b.value()] = v;
  } else {
    start = ref::settle(model, pieces.front().net_injection, 60.0, kDt);
  }
  return ref::integrate(model, pieces, start, kDt);
}

// The tool's end state against the reference: line angles (unwrapped from the same start),
// frequencies, and each end's peak |P|.
void compareWithReference(const Network& net, const SimulationResult& r, const ref::Trace& tr) {
  cedplan::testing::checkAgainstReference(net, r, tr, {kAngleTol, kFrequencyTol, kPeakTol});
}

double wrapped(double theta) { return std::remainder(theta, 2.0 * kPi); }

// Sum of the wrapped line angles around the cycle 4 -> 5 -> 6 -> 4 over 2 pi (Def.: winding number).
int ringWinding(const Network& net, const std::vector<double>& delta) {
  const auto d = [&](const char* id) { return delta[busId(net, id).value()]; };
  const double sum = wrapped(d("4") - d("5")) + wrapped(d("5") - d("6")) + wrapped(d("6") - d("4"));
  return static_cast<int>(std::lround(sum / (2.0 * kPi)));
}

}  // namespace

TEST_CASE("Simulation 3.1: a load step the meshed network carries synchronizes at the predicted COM frequency",
          "[scenario][chapter3]") {
  const Network net = chapter3();
  const Scenario& scenario = scenarioNamed(net, "sim-3.1");
  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.given_start);
  CHECK(r.synchronized);
  CHECK_FALSE(r.slip.detected);
  // Lemma 3.1, eq. (14): dw_COM = (sum P_Ref - sum P0_L) / sum D = (1.5 - 2.5) / (3 (1/R + 0.001) + 3 x 1.0).
  const double sum_d = 3.0 * (1.0 / 0.3141592653589793 + 0.001) + 3.0;
  const double com = (1.5 - 2.5) / sum_d;
  CHECK(r.com.predicted == Approx(com).epsilon(1e-12));
  for (const BusResult& bus : r.buses) CHECK(bus.final_delta_omega == Approx(com).epsilon(1e-6));
  const ref::Trace tr = referenceRun(net, scenario);
  compareWithReference(net, r, tr);
  // Tool: dw = -0.07967 rad/s at every bus (= -1 / 12.552), spread 3.4e-8 rad/s at 60 s; RK4 the same to 1e-6.
}

TEST_CASE("Simulation 3.2: inputs Theorem 3.1 excludes: {1,2,4} and {3,5,6} slip apart across 5-4 and 6-4",
          "[scenario][chapter3]") {
  const Network net = chapter3();
  const Scenario& scenario = scenarioNamed(net, "sim-3.2");
  // Theorem 3.1: the critical cut is {5-4, 6-4}, capacity 1 + 0.5 = 1.5 < imbalance 2 (the other side sums to 0).
  const CutCheck cuts = checkCuts(net, inputsAt(scenario, net.numBuses(), 2.0));
  REQUIRE(cuts.equilibrium_excluded);
  REQUIRE(cuts.critical_cut);
  CHECK(cuts.critical_cut->capacity == Approx(1.5));
  CHECK(cuts.critical_cut->imbalance == Approx(2.0));

  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK_FALSE(r.synchronized);
  CHECK(r.synchronization == Synchronization::Lost);
  REQUIRE(r.slip.detected);
  CHECK_FALSE(r.slip.resynchronized);
  CHECK(lineIds(net, r.slip.lines) == std::vector<std::string>{"5-4", "6-4"});
  REQUIRE(r.slip.groups.size() == 2);
  CHECK(ids(net, r.slip.groups[0]) == std::vector<std::string>{"1", "2", "4"});
  CHECK(ids(net, r.slip.groups[1]) == std::vector<std::string>{"3", "5", "6"});

  const ref::Trace tr = referenceRun(net, scenario);
  std::vector<std::string> slipped;
  double first = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < net.numLines(); ++l)
    if (!std::isnan(tr.slip_time[l])) {
      slipped.push_back(net.line(LineIndex{l}).id);
      first = std::min(first, tr.slip_time[l]);
    }
  CHECK(slipped == std::vector<std::string>{"5-4", "6-4"});
  CHECK(r.slip.first_time == Approx(first).margin(kSlipTimeTol));
  compareWithReference(net, r, tr);
  // Tool: 5-4 slips at 8.642 s (RK4 8.643 s: beyond pi/2 for 1 s; it crosses pi at 12.43 s); groups
  // {1,2,4} | {3,5,6}; -2 turns on 5-4 and 6-4 by 30 s.
}

TEST_CASE("Simulation 3.3: started away from equilibrium, {3,5,6} separates and resynchronizes a turn on",
          "[scenario][chapter3]") {
  const Network net = chapter3();
  const Scenario& scenario = scenarioNamed(net, "sim-3.3");
  REQUIRE(scenario.state);
  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.given_start);
  CHECK_FALSE(r.initial_equilibrium);
  REQUIRE(r.slip.detected);
  CHECK(lineIds(net, r.slip.lines) == std::vector<std::string>{"5-4", "6-4"});
  REQUIRE(r.slip.groups.size() == 2);
  CHECK(ids(net, r.slip.groups[0]) == std::vector<std::string>{"1", "2", "4"});
  CHECK(ids(net, r.slip.groups[1]) == std::vector<std::string>{"3", "5", "6"});
  CHECK(r.slip.resynchronized);
  CHECK(r.synchronization == Synchronization::Resynchronized);
  CHECK_FALSE(r.synchronized);  // a slip is never "synchronized" in the verdict's sense
  CHECK(r.final_frequency_spread < r.spread_band);
  CHECK(r.lines[lineId(net, "5-4").value()].turns == 1);  // theta54 went from 3 rad past pi, one turn on
  CHECK(r.lines[lineId(net, "6-4").value()].turns == 1);
  for (const char* id : {"4-1", "4-2", "5-3", "6-5"}) CHECK(r.lines[lineId(net, id).value()].turns == 0);

  const ref::Trace tr = referenceRun(net, scenario);
  CHECK(!std::isnan(tr.slip_time[lineId(net, "5-4").value()]));
  CHECK(!std::isnan(tr.slip_time[lineId(net, "6-4").value()]));
  const double first = std::min(tr.slip_time[lineId(net, "5-4").value()], tr.slip_time[lineId(net, "6-4").value()]);
  CHECK(r.slip.first_time == Approx(first).margin(kSlipTimeTol));
  // Resynchronized at the equilibrium of the inputs: zero frequency (sum P_Ref = sum P0_L = 1).
  for (const double w : tr.omega) CHECK(std::abs(w) < 1e-6);
  compareWithReference(net, r, tr);
  // Tool: 5-4 crosses pi at 0.2706 s (RK4 0.271 s), then 6-4 (RK4 0.321 s), +1 turn each;
  // resynchronized, spread 8.6e-8 rad/s at 60 s.
}

TEST_CASE("Simulation 3.4: near the winding-number-1 equilibrium it leaves for the stable one, one ring line slipping",
          "[scenario][chapter3]") {
  const Network net = chapter3();
  const Scenario& scenario = scenarioNamed(net, "sim-3.4");
  REQUIRE(scenario.state);
  std::vector<double> start(net.numBuses(), 0.0);
  for (const auto& [b, v] : scenario.state->angles) start[b.value()] = v;
  // The file's start: the text's ring angles but bus 6 moved by 0.01 rad (wrapped differences).
  const auto theta = [&](const std::vector<double>& d, const char* a, const char* b) {
    return wrapped(d[busId(net, a).value()] - d[busId(net, b).value()]);
  };
  CHECK(theta(start, "4", "5") == Approx(5.0 * kPi / 6.0).margin(1e-12));
  CHECK(theta(start, "5", "6") == Approx(kPi / 3.0).margin(0.0101));
  CHECK(theta(start, "4", "6") == Approx(-5.0 * kPi / 6.0).margin(0.0101));
  CHECK(ringWinding(net, start) == 1);
  // ... and without the move it is an equilibrium of the inputs (the reference right-hand side ~ 0).
  std::vector<double> exact = start;
  exact[busId(net, "6").value()] -= 0.01;
  const ref::Model model(net, {});
  std::vector<double> rate;
  model.rate(exact, ref::pieces(net, scenario).front().net_injection, rate);
  for (const double w : rate) CHECK(std::abs(w) < 1e-12);

  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.given_start);
  const ref::Trace tr = referenceRun(net, scenario);
  // The reference: exactly one ring line crosses pi; the winding drops to 0; all lines end
  // inside the principal region (the stable equilibrium).
  std::vector<std::string> crossed;
  for (std::size_t l = 0; l < net.numLines(); ++l)
    if (!std::isnan(tr.slip_time[l])) crossed.push_back(net.line(LineIndex{l}).id);
  REQUIRE(crossed.size() == 1);
  CHECK(ringWinding(net, tr.delta) == 0);
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    CHECK(std::abs(wrapped(tr.delta[line.from.value()] - tr.delta[line.to.value()])) < kPi / 2.0);
  }
  // The tool: the same line slips (one turn), the buses stay one group (a ring line alone
  // separates nothing), and the run re-locks there.
  REQUIRE(r.slip.detected);
  CHECK(lineIds(net, r.slip.lines) == crossed);
  REQUIRE(r.slip.groups.size() == 1);
  CHECK(ids(net, r.slip.groups[0]) == std::vector<std::string>{"1", "2", "3", "4", "5", "6"});
  CHECK(std::abs(r.lines[lineId(net, crossed[0].c_str()).value()].turns) == 1);
  CHECK(r.slip.resynchronized);
  CHECK(r.synchronization == Synchronization::Resynchronized);
  const double first = tr.slip_time[lineId(net, crossed[0].c_str()).value()];
  CHECK(r.slip.first_time == Approx(first).margin(kSlipTimeTol));
  compareWithReference(net, r, tr);
  // Tool: 6-4 crosses pi at 8.0649 s (RK4 8.065 s), +1 turn; one group; resynchronized at winding 0.
}

TEST_CASE("Initial state: given frequencies are checked against those the angles imply (eq. 7)", "[scenario][chapter3]") {
  const Network net = chapter3();
  Scenario scenario = scenarioNamed(net, "sim-3.3");
  const ref::Model model(net, {});
  std::vector<double> start(net.numBuses(), 0.0);
  for (const auto& [b, v] : scenario.state->angles) start[b.value()] = v;
  std::vector<double> implied;
  model.rate(start, ref::pieces(net, scenario).front().net_injection, implied);
  const BusIndex five = busId(net, "5");
  SECTION("the implied frequency is accepted") {
    scenario.state->frequencies = {{five, implied[five.value()]}};
    const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
    CHECK(r.status == SimulationStatus::Ok);
  }
  SECTION("another one is refused, naming the bus and the implied value") {
    scenario.state->frequencies = {{five, implied[five.value()] + 0.01}};
    const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
    CHECK(r.status == SimulationStatus::InvalidInput);
    CHECK_THAT(r.message, Catch::Contains("initial.state.frequencies.5"));
    CHECK_THAT(r.message, Catch::Contains("first order"));
  }
}

TEST_CASE("Initial state: an infinite bus named in the angles is the reference, the others shift with it",
          "[scenario][chapter3]") {
  Network base = gridTied3();
  const std::vector<std::pair<BusIndex, double>> angles{
      {busId(base, "1"), 0.35}, {busId(base, "2"), 0.3}, {busId(base, "3"), 0.25}, {busId(base, "4"), 0.2}};
  Scenario s = base.scenarios()[0];
  s.state = InitialState{angles, {}};
  const std::vector<double> given = givenAngles(s, base.numBuses(), base.infiniteBus());
  CHECK(given[busId(base, "4").value()] == 0.0);
  CHECK(given[busId(base, "1").value()] == Approx(0.15));
  CHECK(given[busId(base, "3").value()] == Approx(0.05));
}
