// Simulations 6.1-6.5 on the three-bus grid-tied microgrid of Fig. 6.5 (examples/grid_tied3.yaml,
// Table 6.6's scenario; 6.5 on its lossy copy tests/data/scenarios/grid_tied3_lossy.yaml, G = 0.2 B),
// each compared with the independent RK4 integration of reference_rk4.hpp and, for lossy lines,
// with both ends' flows computed here from the simulated angles. Readings where SPEC restates
// nothing: 6.1 plain droop through the steps at 5 and 15 s (it settles each time); 6.2 plain
// droop after the 25 s step (it slips on the tie 2-4, as the text says); 6.3 CED at bus 2 on 2-4
// with the gamma_max of eq. (157) (tau_max = 19, margin 1.1) and eps = 0.2: it holds 2-4 within
// pmax; 6.4 the same with gamma_max = 1.2, below eq. (157) and below 5 / 3.5 (bus 2's deficit
// after 25 s over pmax): gamma |P| cannot reach 5 within the capacity 4, so it slips; 6.5 plain droop
// on the lossy copy slips after the 25 s step.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "reference_comparison.hpp"
#include "reference_rk4.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"
#include "support/json_schema.hpp"

using namespace cedplan;
using namespace cedplan::testing;
namespace ref = cedplan::testing::reference;

namespace {

// RK4 step: bus 3 (D = 0.001) on two lines of B = 20 has rate ~4e4 /s; RK4 is stable below
// 2.8 / 4e4 = 7e-5 s, so 2e-5 s (global error far below the tolerances).
constexpr double kDt = 2e-5;
constexpr double kAngleTol = 1e-5;      // rad
constexpr double kFrequencyTol = 1e-6;  // rad/s
constexpr double kPeakTol = 1e-4;       // relative
// Slip times: the tool locates the crossing (of pi, or of pi/2 that starts the 1 s dwell) on its
// step's polynomial, RK4 at its samples.
constexpr double kSlipTimeTol = 5e-3;   // s
constexpr double kGammaMax = 1.1 * 19.0 / 3.5;  // eq. (157): tau_max / pmax with margin 1.1

Network lossyGrid() { return loadNetwork(sourcePath("tests/data/scenarios/grid_tied3_lossy.yaml")); }

SimulationOptions judgedAtDuration(std::size_t samples = 0) {
  SimulationOptions options;
  options.extend = false;
  options.series = samples > 0;
  if (samples > 0) options.series_samples = samples;
  return options;
}

// `s` without its steps at or after `last`, run to `duration`.
Scenario withoutStepsFrom(const Scenario& s, double last, double duration) {
  Scenario out = s;
  out.duration = duration;
  out.steps.erase(std::remove_if(out.steps.begin(), out.steps.end(), [&](const ScenarioStep& x) { return x.at >= last; }),
                  out.steps.end());
  return out;
}

ref::Trace referenceRun(const Network& net, const Scenario& scenario, std::vector<ref::CedLaw> laws,
                        const std::vector<double>& sample_times = {}) {
  const ref::Model model(net, std::move(laws));
  const std::vector<ref::Piece> pieces = ref::pieces(net, scenario);
  // Table 6.6 starts from zero inputs: the steady state is all angles 0.
  return ref::integrate(model, pieces, std::vector<double>(net.numBuses(), 0.0), kDt, sample_times);
}

void compareWithReference(const Network& net, const SimulationResult& r, const ref::Trace& tr) {
  cedplan::testing::checkAgainstReference(net, r, tr, {kAngleTol, kFrequencyTol, kPeakTol});
}

// SPEC §2's lossy flow at bus k, written out: P(k,m) = V_k^2 G - V_k V_m (G cos theta - B sin theta).
double flowAt(double vk, double vm, double g, double b, double theta) {
  return vk * vk * g - vk * vm * (g * std::cos(theta) - b * std::sin(theta));
}

std::vector<std::string> lineIdsOf(const Network& net, const std::vector<LineIndex>& lines) {
  std::vector<std::string> out;
  for (const LineIndex l : lines) out.push_back(net.line(l).id);
  return out;
}

ref::CedLaw cedLaw(const Network& net, double gamma_max, double epsilon) {
  return {busId(net, "2").value(), lineId(net, "2-4").value(), gamma_max, epsilon};
}

}  // namespace

TEST_CASE("Simulation 6.1: plain droop settles after the steps at 5 s and 15 s", "[scenario][chapter6]") {
  const Network net = gridTied3();
  const Scenario scenario = withoutStepsFrom(net.scenarios()[0], 25.0, 60.0);
  REQUIRE(scenario.steps.size() == 2);
  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  CHECK_FALSE(r.slip.detected);
  // After 15 s: P_Ref1 = 1 = P0_L3, so bus 1 feeds bus 3 through bus 2 and the grid exchanges
  // nothing: P(1-2) = P(2-3) = 1, P(2-4) = 0, every frequency 0 (closed form of the lossless KCL).
  CHECK(r.lines[lineId(net, "1-2").value()].final_flow == Approx(1.0).margin(1e-6));
  CHECK(r.lines[lineId(net, "2-3").value()].final_flow == Approx(1.0).margin(1e-6));
  CHECK(r.lines[lineId(net, "2-4").value()].final_flow == Approx(0.0).margin(1e-6));
  for (const BusResult& bus : r.buses) CHECK(std::abs(bus.final_delta_omega) < 1e-6);
  compareWithReference(net, r, referenceRun(net, scenario, {}));
  // Tool: P = 1.0000 / 1.0000 / 0.0000 on 1-2 / 2-3 / 2-4, |dw| < 1e-6 rad/s at 60 s; RK4 the same.
}

TEST_CASE("Simulation 6.2: plain droop slips on the tie 2-4 after the 25 s step", "[scenario][chapter6]") {
  const Network net = gridTied3();
  const Scenario& scenario = net.scenarios()[0];
  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronization == Synchronization::Lost);
  REQUIRE(r.slip.detected);
  CHECK(r.slip.first_time > 25.0);
  REQUIRE(r.slip.lines.size() == 1);
  CHECK(net.line(r.slip.lines[0]).id == "2-4");
  const ref::Trace tr = referenceRun(net, scenario, {});
  CHECK(r.slip.first_time == Approx(tr.slip_time[lineId(net, "2-4").value()]).margin(kSlipTimeTol));
  // Slipping, the tie sweeps every angle: its peak is the capacity B V V = 4 at both ends.
  const LineResult& tie = r.lines[lineId(net, "2-4").value()];
  CHECK(tie.max_abs_flow_from == Approx(4.0).epsilon(1e-6));
  CHECK(tie.max_abs_flow_to == Approx(4.0).epsilon(1e-6));
  CHECK(tie.max_abs_flow_from == Approx(tr.max_from[lineId(net, "2-4").value()]).epsilon(kPeakTol));
  // Tool: slips at 31.3514 s (RK4 31.3514 s), groups {1,2,3} | {4}, peak 4.0000 at both ends.
}

TEST_CASE("Simulation 6.3: CED at bus 2 with the gamma_max of eq. (157) holds 2-4 within pmax", "[scenario][chapter6]") {
  const Network net = gridTied3();
  const Scenario& scenario = net.scenarios()[0];
  const SimulationResult r =
      simulate(net, {{cedAt(net, "2", "2-4", kGammaMax, 0.2)}}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  CHECK(r.synchronized);
  const LineResult& tie = r.lines[lineId(net, "2-4").value()];
  CHECK(tie.max_abs_flow <= 3.5);
  CHECK(tie.max_abs_flow_from == tie.max_abs_flow_to);  // lossless: one |P| at both ends
  CHECK(tie.final_flow_to == Approx(-tie.final_flow).margin(1e-12));
  const ref::Trace tr = referenceRun(net, scenario, {cedLaw(net, kGammaMax, 0.2)});
  compareWithReference(net, r, tr);
  // After 25 s bus 2 needs gamma(|P|) |P| = 5 from the tie (6 to bus 3 less 1 from bus 1): the
  // ramp of eq. (138) gives it at |P| where gamma = 5 / |P|, written out here and solved by bisection.
  double lo = 0.8 * 3.5, hi = 3.5;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ref::gamma(mid, 3.5, kGammaMax, 0.2) * mid < 5.0 ? lo : hi) = mid;
  }
  CHECK(tie.final_flow == Approx(-lo).margin(1e-6));
  CHECK(tie.max_abs_flow == Approx(lo).margin(1e-6));
  // Tool: |P(2-4)| settles at 2.9018 (gamma 1.723, gamma |P| = 5.000), max 2.9018 < pmax 3.5; RK4 and the bisection agree.
}

TEST_CASE("Simulation 6.4: a gamma_max below eq. (157) does not hold 2-4", "[scenario][chapter6]") {
  const Network net = gridTied3();
  // Table 6.6 run to 60 s: past the ramp the drift toward the slip is slow (the angle is still at
  // -1.48 rad at 35 s, a saddle-node ghost), so the run is longer than the table's 35 s.
  const Scenario scenario = withoutStepsFrom(net.scenarios()[0], 1e9, 60.0);
  const SimulationResult r = simulate(net, {{cedAt(net, "2", "2-4", 1.2, 0.2)}}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  const ref::Trace tr = referenceRun(net, scenario, {cedLaw(net, 1.2, 0.2)});
  const std::size_t tie = lineId(net, "2-4").value();
  CHECK(r.synchronization == Synchronization::Lost);
  REQUIRE(r.slip.detected);
  CHECK(lineIdsOf(net, r.slip.lines) == std::vector<std::string>{"2-4"});
  CHECK(r.slip.first_time > 25.0);
  CHECK(r.slip.first_time == Approx(tr.slip_time[tie]).margin(kSlipTimeTol));
  CHECK(r.lines[tie].max_abs_flow == Approx(4.0).epsilon(1e-6));  // slipping: the capacity
  CHECK(tr.max_from[tie] == Approx(4.0).epsilon(kPeakTol));
  compareWithReference(net, r, tr);
  // Tool: slips at 38.7142 s (RK4 38.7142 s), peak 4.0000.
}

TEST_CASE("Simulation 6.5: lossy lines, plain droop slips after the 25 s step; both ends reported", "[scenario][chapter6]") {
  const Network net = lossyGrid();
  REQUIRE_FALSE(net.isLossless());
  const Scenario& scenario = net.scenarios()[0];
  const SimulationResult r = simulate(net, {}, scenario, judgedAtDuration(71));
  REQUIRE(r.status == SimulationStatus::Ok);
  REQUIRE(r.slip.detected);
  CHECK(r.slip.first_time > 25.0);
  REQUIRE(r.slip.lines.size() == 1);
  CHECK(net.line(r.slip.lines[0]).id == "2-4");

  const std::vector<double>& times = r.series.time;
  REQUIRE(times.size() == 71);
  const ref::Trace tr = referenceRun(net, scenario, {}, times);
  CHECK(r.slip.first_time == Approx(tr.slip_time[lineId(net, "2-4").value()]).margin(kSlipTimeTol));
  compareWithReference(net, r, tr);

  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& line = net.line(LineIndex{l});
    INFO("line " << line.id);
    const double vf = net.bus(line.from).voltage, vt = net.bus(line.to).voltage;
    const LineResult& lr = r.lines[l];
    // Final flows at both ends from the tool's own final angle.
    CHECK(lr.final_flow == Approx(flowAt(vf, vt, line.conductance, line.susceptance, lr.final_angle)).margin(1e-9));
    CHECK(lr.final_flow_to == Approx(flowAt(vt, vf, line.conductance, line.susceptance, -lr.final_angle)).margin(1e-9));
    // pmax judged at both ends (the default limit_at): the larger end.
    CHECK(line.limit_at == LimitAt::Both);
    CHECK(lr.max_abs_flow == std::max(lr.max_abs_flow_from, lr.max_abs_flow_to));
    // The series, both ends, against the reference's angles at the same times.
    for (std::size_t i = 0; i < times.size(); ++i) {
      const std::vector<double>& d = tr.samples[i].second;
      const double theta = d[line.from.value()] - d[line.to.value()];
      CHECK(r.series.flow[i * net.numLines() + l] ==
            Approx(flowAt(vf, vt, line.conductance, line.susceptance, theta)).margin(1e-4));
      CHECK(r.series.flow_to[i * net.numLines() + l] ==
            Approx(flowAt(vt, vf, line.conductance, line.susceptance, -theta)).margin(1e-4));
    }
  }
  // Slipping, the tie sweeps every angle: max over theta of P(k,m) is G + sqrt(G^2 + B^2) at
  // either end (V = 1): 0.8 + sqrt(0.64 + 16) = 4.8792.
  const LineResult& tie = r.lines[lineId(net, "2-4").value()];
  const double peak = 0.8 + std::sqrt(0.8 * 0.8 + 16.0);
  CHECK(tie.max_abs_flow_from == Approx(peak).epsilon(1e-6));
  CHECK(tie.max_abs_flow_to == Approx(peak).epsilon(1e-6));
  // Tool: slips at 29.4119 s (RK4 29.4119 s); 2-4 peaks 4.8792 at both ends; 1-2 6.3074 at bus 1, 5.9242 at bus 2.
}

TEST_CASE("Lossy tie under CED at bus 2 (own end measured, loss-aware target): both ends within pmax",
          "[scenario][chapter6]") {
  const Network net = lossyGrid();
  const Scenario& scenario = net.scenarios()[0];
  const Line& line = net.line(lineId(net, "2-4"));
  // The own-end target, by hand from the SPEC's lossy flow at V = 1: power flowing into bus 2
  // arrives reduced, so the grid end reaches pmax first, at P(4,2) = G - G cos(phi) + B sin(phi)
  // = pmax, i.e. phi* = atan2(G, B) + asin((pmax - G) / |Y|); bus 2's own end then carries
  // P(2,4) = -(G - G cos(phi*) - B sin(phi*)) in magnitude = pmax - 2 G (1 - cos(phi*)).
  const double g = line.conductance, b = line.susceptance, pmax = line.pmax;
  const double phi = std::atan2(g, b) + std::asin((pmax - g) / std::hypot(g, b));
  const double target = pmax - 2.0 * g * (1.0 - std::cos(phi));
  CHECK(cedFlowLimit(net, lineId(net, "2-4"), busId(net, "2")) == Approx(target).epsilon(1e-12));
  const SimulationResult r = simulate(net, {{cedAt(net, "2", "2-4", kGammaMax, 0.2)}}, scenario, judgedAtDuration());
  REQUIRE(r.status == SimulationStatus::Ok);
  ref::CedLaw law = cedLaw(net, kGammaMax, 0.2);
  law.limit = target;
  const ref::Trace tr = referenceRun(net, scenario, {law});
  compareWithReference(net, r, tr);
  const LineResult& tie = r.lines[lineId(net, "2-4").value()];
  // Eq. (1): the CED inverter at bus 2 bounds |P(2,4)| (its end) by the ramp of eq. (138) on the
  // target; the ends differ by the line's loss, P(2,4) + P(4,2) = 2 G (1 - cos theta) at V = 1,
  // and limit_at: both judges the larger, which the target keeps within pmax.
  CHECK(tie.max_abs_flow_from <= target);
  CHECK(tie.max_abs_flow_to <= pmax);
  CHECK(tie.max_abs_flow == std::max(tie.max_abs_flow_from, tie.max_abs_flow_to));
  CHECK(tie.max_abs_flow <= pmax);  // limit_at: both, judged: not violated
  CHECK(tie.final_flow_to == Approx(flowAt(1.0, 1.0, line.conductance, line.susceptance, -tie.final_angle)).margin(1e-9));
  CHECK(r.ced[0].gamma_peak == Approx(ref::gamma(tie.max_abs_flow_from, target, kGammaMax, 0.2)).epsilon(1e-9));
  // Before the target (the ramp on pmax, wt14b's reading) the grid end reached 3.5897 > 3.5.
}

TEST_CASE("limit_at: pmax judged at the from end, the to end, or both", "[scenario][chapter6]") {
  const Network lossy = lossyGrid();
  const Scenario scenario = withoutStepsFrom(lossy.scenarios()[0], 25.0, 24.9);
  for (const LimitAt at : {LimitAt::Both, LimitAt::From, LimitAt::To}) {
    std::vector<Line> lines = lossy.lines();
    for (Line& l : lines) l.limit_at = at;
    const Network net(lossy.name(), lossy.buses(), lines, {scenario});
    const SimulationResult r = simulate(net, {}, net.scenarios()[0], judgedAtDuration());
    REQUIRE(r.status == SimulationStatus::Ok);
    for (const LineResult& lr : r.lines) {
      const double expected = at == LimitAt::From ? lr.max_abs_flow_from
                              : at == LimitAt::To ? lr.max_abs_flow_to
                                                  : std::max(lr.max_abs_flow_from, lr.max_abs_flow_to);
      CHECK(lr.max_abs_flow == Approx(expected).epsilon(1e-12));
    }
    // The lossy ends differ: 1-2 carries 1 p.u. toward bus 2, which receives less.
    const LineResult& feeder = r.lines[lineId(net, "1-2").value()];
    CHECK(feeder.max_abs_flow_from > feeder.max_abs_flow_to);
  }
}
