// Flow maxima located inside CVODE's steps (RunMonitor's peak search on the step polynomial of a
// line's two end states) against a dense reference: a fixed-step classical Runge-Kutta integration
// of the same right-hand side, its step far below the fastest time constant, with the maximum of
// max(|P(from,to)|, |P(to,from)|) over its grid refined on the cubic Hermite interpolant of each
// line angle around each discrete peak.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cedplan/simulation/droop_dynamics.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "simulation_fixtures.hpp"
#include "support/example_networks.hpp"
#include "support/generators.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

// Largest Gershgorin radius of the Jacobian at `state`: a bound on its spectral radius.
double jacobianBound(const DroopDynamics& dynamics, std::span<const double> state) {
  std::vector<double> values(dynamics.jacobianPattern().column.size());
  dynamics.jacobianValues(state, values);
  const JacobianPattern& p = dynamics.jacobianPattern();
  double bound = 0.0;
  for (std::size_t r = 0; r + 1 < p.row_start.size(); ++r) {
    double row = 0.0;
    for (std::size_t k = p.row_start[r]; k < p.row_start[r + 1]; ++k) row += std::abs(values[k]);
    bound = std::max(bound, row);
  }
  return bound;
}

// A grid point of one line: time, line angle, its rate, and the flow measure.
struct LinePoint {
  double t, theta, rate, measure;
};

double measureAt(const DroopDynamics& dynamics, LineIndex line, double theta) {
  const LineFlow f = dynamics.flowAt(line, theta);
  return std::max(std::abs(f.from_end), std::abs(f.to_end));
}

// The largest flow measure on [a.t, c.t] (b between, a discrete peak), by golden-section search on
// the cubic Hermite interpolant of the line angle through the three points (error O(dt^4)).
double refinedPeak(const DroopDynamics& dynamics, LineIndex line, const LinePoint& a, const LinePoint& b,
                   const LinePoint& c) {
  const auto theta = [&](double t) {
    const LinePoint& p = t <= b.t ? a : b;
    const LinePoint& q = t <= b.t ? b : c;
    const double h = q.t - p.t;
    const double s = (t - p.t) / h;
    return (2 * s * s * s - 3 * s * s + 1) * p.theta + (s * s * s - 2 * s * s + s) * h * p.rate +
           (-2 * s * s * s + 3 * s * s) * q.theta + (s * s * s - s * s) * h * q.rate;
  };
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = a.t, hi = c.t;
  for (int i = 0; i < 60; ++i) {
    const double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
    if (measureAt(dynamics, line, theta(x1)) > measureAt(dynamics, line, theta(x2))) hi = x2; else lo = x1;
  }
  return measureAt(dynamics, line, theta((lo + hi) / 2.0));
}

// Per line, the maximum over [0, duration] of the flow measure along an RK4 integration with
// steps of `fraction` / (twice the Jacobian bound at the start of each segment), each segment's
// grid ending on its boundary; every discrete peak refined on the Hermite interpolant.
std::vector<double> referenceMaxima(const Network& net, const ControlConfiguration& control, const Scenario& scenario,
                                    std::vector<double> y, double fraction) {
  DroopDynamics dynamics(net, control);
  std::vector<double> bounds{0.0};
  for (const ScenarioStep& s : scenario.steps)
    if (s.at > 0.0 && s.at < scenario.duration) bounds.push_back(s.at);
  bounds.push_back(scenario.duration);
  const std::size_t n = y.size();
  const std::size_t lines = net.numLines();
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  std::vector<double> best(lines, 0.0);
  for (std::size_t seg = 0; seg + 1 < bounds.size(); ++seg) {
    dynamics.setInputs(inputsAt(scenario, net.numBuses(), bounds[seg]));
    const double length = bounds[seg + 1] - bounds[seg];
    const double rate = std::max(2.0 * jacobianBound(dynamics, y), 1.0);
    const auto steps = static_cast<std::size_t>(std::ceil(length * rate / fraction));
    const double dt = length / static_cast<double>(steps);
    // The last two grid points of each line in this segment (a kink at a boundary is no peak).
    std::vector<LinePoint> before(lines), at(lines);
    const auto record = [&](std::size_t i) {
      dynamics.derivative(y, k1);
      const double t = bounds[seg] + static_cast<double>(i) * dt;
      for (std::size_t l = 0; l < lines; ++l) {
        const LineIndex line{l};
        const Line& ends = net.line(line);
        const std::size_t sf = dynamics.stateOf(ends.from), st = dynamics.stateOf(ends.to);
        const double theta_rate = (sf == DroopDynamics::kNoState ? 0.0 : k1[sf]) -
                                  (st == DroopDynamics::kNoState ? 0.0 : k1[st]);
        const double theta = dynamics.lineAngle(line, y);
        const LinePoint now{t, theta, theta_rate, measureAt(dynamics, line, theta)};
        best[l] = std::max(best[l], now.measure);
        if (i >= 2 && before[l].measure < at[l].measure && at[l].measure >= now.measure)
          best[l] = std::max(best[l], refinedPeak(dynamics, line, before[l], at[l], now));
        before[l] = at[l];
        at[l] = now;
      }
    };
    record(0);
    for (std::size_t i = 1; i <= steps; ++i) {
      const auto stage = [&](const std::vector<double>& k, double h, std::vector<double>& out) {
        for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + h * k[s];
        dynamics.derivative(tmp, out);
      };
      stage(k1, dt / 2.0, k2);  // k1: the derivative at y, from record()
      stage(k2, dt / 2.0, k3);
      stage(k3, dt, k4);
      for (std::size_t s = 0; s < n; ++s) y[s] += dt / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]);
      record(i);
    }
  }
  return best;
}

struct Case {
  Network network;
  ControlConfiguration control;
  Scenario scenario;
};

// A random mesh (lossy when g_over_b > 0) with a step between two random operating points (scaled).
Case randomCase(std::uint64_t seed, const GeneratorOptions& shape, double g_over_b, double scale = 0.5) {
  const Network base = randomNetwork(shape, seed);
  std::vector<Line> lines = base.lines();
  for (Line& l : lines) l.conductance = g_over_b * l.susceptance;
  Network net(base.name(), base.buses(), lines);
  std::mt19937_64 rng(seed);
  const auto scaled = [&] {
    Injections in = randomInjections(net, rng);
    for (double& p : in.pref) p *= scale;
    for (double& p : in.pload) p *= scale;
    return in;
  };
  const Injections before = scaled();
  const Injections after = scaled();
  Scenario scenario = stepScenario(before, 1.0, after, 6.0);
  return {std::move(net), {}, std::move(scenario)};
}

std::vector<Case> cases() {
  std::vector<Case> out;
  const Network six = sixBusRadial();
  out.push_back({six, {{cedAt(six, "3", "3-4", 9.9, 0.2)}}, six.scenarios()[0]});
  out.push_back({six, {}, six.scenarios()[0]});
  GeneratorOptions mesh;
  mesh.num_buses = 12;
  mesh.extra_lines = 6;
  mesh.network_bus_fraction = 0.0;
  out.push_back(randomCase(3, mesh, 0.0));
  out.push_back(randomCase(4, mesh, 0.15));
  mesh.with_infinite_bus = true;
  mesh.network_bus_fraction = 0.2;  // passive buses: time constants of ms
  out.push_back(randomCase(5, mesh, 0.0));
  // Above kSparseJacobianStates: sparse Cholesky (lossless plain droop) and KLU (lossy). Not in
  // the sanitized build, whose uninlined Eigen and RK4 loops would take minutes here (its memory
  // check of both paths is test_sparse_solver.cpp).
  if (CEDPLAN_SANITIZED_BUILD) return out;
  GeneratorOptions large;
  large.num_buses = 80;
  large.extra_lines = 25;
  large.network_bus_fraction = 0.0;
  out.push_back(randomCase(6, large, 0.0, 0.2));
  out.push_back(randomCase(7, large, 0.1, 0.2));
  return out;
}

// Every line's reported maximum against the reference; returns the largest difference.
double largestDifference(const Case& c, const SimulationOptions& options) {
  const SimulationResult r = simulate(c.network, c.control, c.scenario, options);
  REQUIRE(r.status == SimulationStatus::Ok);
  REQUIRE(r.initial_equilibrium);
  DroopDynamics dynamics(c.network, c.control);
  std::vector<double> y0(dynamics.numStates());
  for (std::size_t s = 0; s < y0.size(); ++s) y0[s] = r.initial_equilibrium->angles[dynamics.busOf(s).value()];
  const std::vector<double> reference = referenceMaxima(c.network, c.control, c.scenario, y0, 0.02);
  // The reference itself has converged: half its step changes no maximum by more than 1e-9.
  const std::vector<double> finer = referenceMaxima(c.network, c.control, c.scenario, y0, 0.01);
  double largest = 0.0;
  for (std::size_t l = 0; l < c.network.numLines(); ++l) {
    INFO(c.network.name() << " line " << c.network.line(LineIndex{l}).id << ": reported "
                          << r.lines[l].max_abs_flow << ", reference " << reference[l] << ", finer " << finer[l]);
    REQUIRE(std::abs(reference[l] - finer[l]) <= 1e-9);
    largest = std::max(largest, std::abs(r.lines[l].max_abs_flow - reference[l]));
  }
  return largest;
}

}  // namespace

TEST_CASE("Flow maxima inside steps match a dense reference integration", "[accuracy][peaks]") {
  SimulationOptions loose;  // defaults: rtol 1e-8, atol 1e-10
  loose.extend = false;
  SimulationOptions tight = accurateOptions();  // rtol 1e-10, atol 1e-12
  tight.extend = false;
  for (const Case& c : cases()) {
    INFO(c.network.name() << (c.control.ced.empty() ? "" : " with CED"));
    // The peak is exact to the integration: its error is that of the state (up to ~30 rtol x |P|
    // here, |P| ~ 1 p.u.), where the maximum over the internal steps alone misses by up to 1e-4.
    CHECK(largestDifference(c, loose) <= 5e-7);
    CHECK(largestDifference(c, tight) <= 5e-9);
  }
}
