// Verification-simulation benchmarks: CVODE BDF + analytic Jacobian against a fixed-step
// explicit RK4 reference whose step is small enough for the stiff network buses.
//   (a) grid-tied3, scenario table-6.6 (35 s, three steps), CED at bus 2 on 2-4
//   (b) a generated 120-bus meshed microgrid (tree + 40 lines), 10 s, one load step
// Each RK4 run reports, as counters, its step size and the largest relative difference of its
// figures (max |P| per line, final dw and P_G per bus) from the CVODE run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "cedplan/model/bounded_gain.hpp"
#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/simulator.hpp"

namespace {

using namespace cedplan;

constexpr double kInf = std::numeric_limits<double>::infinity();

Bus inverter(std::string id, double r, double pg_min, double pg_max, double pl_max) {
  Bus b;
  b.id = std::move(id);
  b.kind = BusKind::Inverter;
  b.droop_gain = r;
  b.load_damping = 0.001;
  b.pg_min = pg_min;
  b.pg_max = pg_max;
  b.pl_max = pl_max;
  return b;
}

Line line(std::size_t from, std::size_t to, double b, double pmax, std::string id) {
  Line l;
  l.from = BusIndex{from};
  l.to = BusIndex{to};
  l.susceptance = b;
  l.pmax = pmax;
  l.id = std::move(id);
  return l;
}

InputChange change(std::vector<std::pair<std::size_t, double>> pref, std::vector<std::pair<std::size_t, double>> pload) {
  InputChange c;
  for (auto [b, v] : pref) c.pref.emplace_back(BusIndex{b}, v);
  for (auto [b, v] : pload) c.pload.emplace_back(BusIndex{b}, v);
  return c;
}

// examples/grid_tied3.yaml with its scenario table-6.6.
Network gridTied3() {
  const double r = std::numbers::pi / 10.0;
  Bus passive;
  passive.id = "3";
  passive.kind = BusKind::Network;
  passive.load_damping = 0.001;
  passive.pl_max = 6.0;
  Bus grid;
  grid.id = "4";
  grid.kind = BusKind::Infinite;
  grid.pg_min = -kInf;
  grid.pg_max = kInf;
  Scenario s;
  s.name = "table-6.6";
  s.duration = 35.0;
  s.initial = change({{0, 0.0}, {1, 0.0}}, {{0, 0.0}, {1, 0.0}, {2, 0.0}});
  s.steps = {{5.0, change({{0, 1.0}}, {})}, {15.0, change({}, {{2, 1.0}})}, {25.0, change({}, {{2, 6.0}})}};
  return Network("grid-tied3", {inverter("1", r, 0, 1, 5), inverter("2", r, -2, 2, 6), passive, grid},
                 {line(0, 1, 20, 7, "1-2"), line(1, 2, 20, 7, "2-3"), line(1, 3, 4, 3.5, "2-4")}, {s});
}

// A deterministic 120-bus meshed islanded microgrid: a random feeder tree (each bus attached to
// one of the 8 before it), 40 extra lines between buses at most 12 apart, B in [5, 20] p.u.,
// V in [0.95, 1.05], 20% passive network buses (D' in [0.001, 0.01]), inverters with R in
// [0.05, 0.3] rad/s per p.u.; light inputs (P_Ref, P0_L in [0, 0.5]) and at t = 1 s a 1 p.u.
// load step at bus 60.
Network meshed120() {
  constexpr std::size_t n = 120;
  std::mt19937_64 rng(20240613);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Bus> buses(n);
  std::vector<std::pair<std::size_t, double>> pref, pload;
  for (std::size_t b = 0; b < n; ++b) {
    Bus& bus = buses[b];
    bus.id = std::to_string(b + 1);
    bus.voltage = 0.95 + 0.1 * unit(rng);
    bus.pl_max = 2.0;
    if (b % 5 == 4) {
      bus.kind = BusKind::Network;
      bus.load_damping = 0.001 + 0.009 * unit(rng);
    } else {
      bus.kind = BusKind::Inverter;
      bus.droop_gain = 0.05 + 0.25 * unit(rng);
      bus.load_damping = 0.001;
      bus.pg_min = -1.0;
      bus.pg_max = 1.0;
      pref.emplace_back(b, 0.5 * unit(rng));
    }
    pload.emplace_back(b, 0.5 * unit(rng));
  }
  std::vector<Line> lines;
  std::vector<std::pair<std::size_t, std::size_t>> used;
  const auto add = [&](std::size_t a, std::size_t b) {
    const std::pair<std::size_t, std::size_t> key{std::min(a, b), std::max(a, b)};
    if (a == b || std::find(used.begin(), used.end(), key) != used.end()) return false;
    used.push_back(key);
    const double susceptance = 5.0 + 15.0 * unit(rng);
    const double capacity = susceptance * buses[a].voltage * buses[b].voltage;
    lines.push_back(line(a, b, susceptance, 0.6 * capacity, buses[a].id + "-" + buses[b].id));
    return true;
  };
  for (std::size_t b = 1; b < n; ++b)
    add(std::uniform_int_distribution<std::size_t>(b < 8 ? 0 : b - 8, b - 1)(rng), b);
  for (std::size_t added = 0; added < 40;) {
    const std::size_t a = std::uniform_int_distribution<std::size_t>(0, n - 13)(rng);
    if (add(a, a + std::uniform_int_distribution<std::size_t>(2, 12)(rng))) ++added;
  }
  Scenario s;
  s.name = "load-step";
  s.duration = 10.0;
  s.initial = change(pref, pload);
  s.steps = {{1.0, change({}, {{59, 1.0}})}};
  return Network("meshed-120", std::move(buses), std::move(lines), {s});
}

ControlConfiguration gridTiedCed(const Network& net) {
  return {{{*net.findBus("2"), *net.findLine("2-4"), 1.1 * 19.0 / 3.5, 0.2}}};
}

// Figures a run reports: max |P| per line, final dw and P_G per bus.
struct Figures {
  std::vector<double> max_flow, final_dw, final_pg;
};

Figures figuresOf(const SimulationResult& r) {
  Figures f;
  for (const LineResult& l : r.lines) f.max_flow.push_back(l.max_abs_flow);
  for (const BusResult& b : r.buses) {
    f.final_dw.push_back(b.final_delta_omega);
    f.final_pg.push_back(b.final_pg);
  }
  return f;
}

double maxRelativeDifference(const Figures& a, const Figures& b) {
  double worst = 0.0;
  const auto cmp = [&](const std::vector<double>& x, const std::vector<double>& y, double floor) {
    for (std::size_t i = 0; i < x.size(); ++i)
      worst = std::max(worst, std::abs(x[i] - y[i]) / std::max({std::abs(x[i]), std::abs(y[i]), floor}));
  };
  cmp(a.max_flow, b.max_flow, 1e-3);
  cmp(a.final_dw, b.final_dw, 1e-3);
  cmp(a.final_pg, b.final_pg, 1e-3);
  return worst;
}

// Fixed-step classical RK4 with the step h = 2.5 / rho, rho a Gershgorin bound of the Jacobian's
// spectral radius over all states (cos = 1, largest CED slope gamma_max + (gamma_max-1)/epsilon);
// RK4's real stability interval is 2.785 / rho. Starts from the CVODE run's initial equilibrium.
struct Rk4Run {
  Figures figures;
  double step = 0.0;
  long steps = 0;
};

Rk4Run rk4(const Network& net, const ControlConfiguration& control, const Scenario& scenario,
           const std::vector<double>& initial_angles) {
  DroopDynamics dyn(net, control);
  const std::size_t n = dyn.numStates();
  std::vector<double> bound(n, 0.0);
  for (std::size_t l = 0; l < net.numLines(); ++l) {
    const Line& ln = net.line(LineIndex{l});
    for (const BusIndex end : {ln.from, ln.to}) {
      const std::size_t s = dyn.stateOf(end);
      if (s == DroopDynamics::kNoState) continue;
      double slope = 1.0;
      for (const CedControl& c : control.ced)
        if (c.bus == end && c.line == LineIndex{l}) slope = c.gamma_max + (c.gamma_max - 1.0) / c.epsilon;
      bound[s] += 2.0 * slope * (net.capacity(LineIndex{l}) + std::abs(ln.conductance)) / dyn.dampingOf(s);
    }
  }
  Rk4Run run;
  run.step = 2.5 / *std::max_element(bound.begin(), bound.end());
  std::vector<double> y(n), k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (std::size_t s = 0; s < n; ++s) y[s] = initial_angles[dyn.busOf(s).value()];
  std::vector<double> max_flow(net.numLines(), 0.0);
  const auto track = [&] {
    for (std::size_t l = 0; l < net.numLines(); ++l) {
      const LineFlow f = dyn.flow(LineIndex{l}, y);
      max_flow[l] = std::max({max_flow[l], std::abs(f.from_end), std::abs(f.to_end)});
    }
  };
  std::vector<double> times;
  for (const ScenarioStep& st : scenario.steps) times.push_back(st.at);
  times.push_back(scenario.duration);
  double t = 0.0;
  track();
  for (const double t_end : times) {
    dyn.setInputs(inputsAt(scenario, net.numBuses(), t));
    while (t < t_end) {
      const double h = std::min(run.step, t_end - t);
      dyn.derivative(y, k1);
      for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + 0.5 * h * k1[s];
      dyn.derivative(tmp, k2);
      for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + 0.5 * h * k2[s];
      dyn.derivative(tmp, k3);
      for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + h * k3[s];
      dyn.derivative(tmp, k4);
      for (std::size_t s = 0; s < n; ++s) y[s] += h / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]);
      t = t_end - t <= run.step ? t_end : t + h;
      ++run.steps;
      track();
    }
  }
  dyn.derivative(y, k1);
  run.figures.max_flow = max_flow;
  for (std::size_t b = 0; b < net.numBuses(); ++b) {
    const std::size_t s = dyn.stateOf(BusIndex{b});
    const double dw = s == DroopDynamics::kNoState ? 0.0 : k1[s];
    run.figures.final_dw.push_back(dw);
    run.figures.final_pg.push_back(dyn.generation(BusIndex{b}, y, dw));
  }
  return run;
}

void reportCvode(benchmark::State& state, const SimulationResult& r) {
  state.counters["steps"] = static_cast<double>(r.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(r.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(r.stats.jacobian_evals);
  state.counters["synchronized"] = r.synchronized ? 1 : 0;
  state.counters["phase_slip"] = r.slip.detected ? 1 : 0;
  state.counters["final_spread"] = r.final_frequency_spread;
  state.counters["sparse"] = r.stats.sparse ? 1 : 0;
}

void runCvode(benchmark::State& state, const Network& net, const ControlConfiguration& control) {
  const SimulationOptions options;
  SimulationResult last;
  for (auto _ : state) {
    last = simulate(net, control, net.scenarios()[0], options);
    benchmark::DoNotOptimize(last.lines.data());
  }
  if (last.status != SimulationStatus::Ok) state.SkipWithError(last.message.c_str());
  reportCvode(state, last);
}

void runRk4(benchmark::State& state, const Network& net, const ControlConfiguration& control) {
  const SimulationResult reference = simulate(net, control, net.scenarios()[0], SimulationOptions{});
  if (reference.status != SimulationStatus::Ok || !reference.initial_equilibrium) {
    state.SkipWithError(reference.message.c_str());
    return;
  }
  Rk4Run last;
  for (auto _ : state) {
    last = rk4(net, control, net.scenarios()[0], reference.initial_equilibrium->angles);
    benchmark::DoNotOptimize(last.figures.max_flow.data());
  }
  state.counters["step_size"] = last.step;
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rhs_evals"] = static_cast<double>(4 * last.steps);
  state.counters["max_rel_diff_vs_cvode"] = maxRelativeDifference(last.figures, figuresOf(reference));
}

void BM_GridTied3_Ced_Cvode(benchmark::State& state) {
  const Network net = gridTied3();
  runCvode(state, net, gridTiedCed(net));
}
void BM_GridTied3_Ced_Rk4(benchmark::State& state) {
  const Network net = gridTied3();
  runRk4(state, net, gridTiedCed(net));
}
void BM_Meshed120_Droop_Cvode(benchmark::State& state) {
  const Network net = meshed120();
  runCvode(state, net, {});
}
void BM_Meshed120_Droop_Rk4(benchmark::State& state) {
  const Network net = meshed120();
  runRk4(state, net, {});
}

}  // namespace

BENCHMARK(BM_GridTied3_Ced_Cvode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridTied3_Ced_Rk4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Meshed120_Droop_Cvode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Meshed120_Droop_Rk4)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
