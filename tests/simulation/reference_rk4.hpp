#pragma once
// An independent integration of the model of SPEC §2 for the scenario tests (Simulations 3.x and
// 6.x): classical fixed-step RK4 on eq. (7),
//   d delta_k / dt = (1 / D_k) [P_Ref,k - P0_L,k - sum_m P(k,m)],   D_k = 1/R_k + D'_k (D'_k at network buses),
// with each line's flow measured at its own end, P(k,m) = V_k^2 G - V_k V_m (G cos theta - B sin theta),
// theta = delta_k - delta_m (G = 0: eq. (2)), infinite buses fixed at angle 0, and the single-line
// CED law of eqs. (137)-(139): the CED bus multiplies its own end's flow on its line by
// gamma(|P|) of eq. (138). Written here from the SPEC, not from the library: it reads only the
// parameters of the Network and the Scenario, never DroopDynamics or the simulator.
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "cedplan/model/network.hpp"

namespace cedplan::testing::reference {

struct CedLaw {
  std::size_t bus = 0;
  std::size_t line = 0;
  double gamma_max = 1.0;
  double epsilon = 0.2;
  double limit = 0.0;  // the |P| the ramp enforces at the CED bus; 0: the line's pmax
};

// eq. (138).
inline double gamma(double abs_p, double pmax, double gamma_max, double epsilon) {
  const double start = (1.0 - epsilon) * pmax;
  if (abs_p <= start) return 1.0;
  if (abs_p >= pmax) return gamma_max;
  return 1.0 + (gamma_max - 1.0) * (abs_p - start) / (epsilon * pmax);
}

struct Model {
  struct RefLine {
    std::size_t from, to;
    double B, G, v_from, v_to, pmax;
  };
  std::vector<double> D;  // per bus; 0 at an infinite bus (fixed)
  std::vector<bool> fixed;
  std::vector<RefLine> lines;
  std::vector<CedLaw> ced;

  Model(const Network& net, std::vector<CedLaw> laws) : ced(std::move(laws)) {
    for (const Bus& b : net.buses()) {
      fixed.push_back(b.kind == BusKind::Infinite);
      D.push_back(b.kind == BusKind::Inverter ? 1.0 / b.droop_gain + b.load_damping
                  : b.kind == BusKind::Network ? b.load_damping
                                               : 0.0);
    }
    for (const Line& l : net.lines())
      lines.push_back({l.from.value(), l.to.value(), l.susceptance, l.conductance, net.bus(l.from).voltage,
                       net.bus(l.to).voltage, l.pmax});
  }

  // P(from,to) and P(to,from) at line angle theta = delta_from - delta_to.
  [[nodiscard]] std::pair<double, double> flows(std::size_t l, double theta) const {
    const RefLine& x = lines[l];
    const double vv = x.v_from * x.v_to;
    const double from = x.v_from * x.v_from * x.G - vv * (x.G * std::cos(theta) - x.B * std::sin(theta));
    const double to = x.v_to * x.v_to * x.G - vv * (x.G * std::cos(-theta) - x.B * std::sin(-theta));
    return {from, to};
  }

  void rate(const std::vector<double>& delta, const std::vector<double>& net_injection, std::vector<double>& out) const {
    std::vector<double> sum(delta.size(), 0.0);
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const auto [pf, pt] = flows(l, delta[lines[l].from] - delta[lines[l].to]);
      double ef = pf, et = pt;
      for (const CedLaw& c : ced) {
        if (c.line != l) continue;
        const double limit = c.limit > 0.0 ? c.limit : lines[l].pmax;
        if (c.bus == lines[l].from) ef = gamma(std::abs(pf), limit, c.gamma_max, c.epsilon) * pf;
        if (c.bus == lines[l].to) et = gamma(std::abs(pt), limit, c.gamma_max, c.epsilon) * pt;
      }
      sum[lines[l].from] += ef;
      sum[lines[l].to] += et;
    }
    out.assign(delta.size(), 0.0);
    for (std::size_t k = 0; k < delta.size(); ++k)
      if (!fixed[k]) out[k] = (net_injection[k] - sum[k]) / D[k];
  }
};

// The inputs P_Ref - P0_L per bus in force on each piece of the scenario, applied here from the
// scenario's own data (values not named are 0; a step changes only what it names).
struct Piece {
  double t0, t1;
  std::vector<double> net_injection;
};

inline std::vector<Piece> pieces(const Network& net, const Scenario& scenario) {
  std::vector<double> pref(net.numBuses(), 0.0), pload(net.numBuses(), 0.0);
  for (const auto& [b, v] : scenario.initial.pref) pref[b.value()] = v;
  for (const auto& [b, v] : scenario.initial.pload) pload[b.value()] = v;
  std::vector<Piece> out;
  double t = 0.0;
  const auto push = [&](double t1) {
    std::vector<double> net_injection(net.numBuses());
    for (std::size_t k = 0; k < net.numBuses(); ++k) net_injection[k] = pref[k] - pload[k];
    if (t1 > t) out.push_back({t, t1, net_injection});
    t = std::max(t, t1);
  };
  for (const ScenarioStep& step : scenario.steps) {
    push(step.at);
    for (const auto& [b, v] : step.change.pref) pref[b.value()] = v;
    for (const auto& [b, v] : step.change.pload) pload[b.value()] = v;
  }
  push(scenario.duration);
  return out;
}

struct Trace {
  std::vector<double> delta;        // final bus angles (unwrapped, infinite bus 0)
  std::vector<double> omega;        // final d delta / dt
  std::vector<double> max_from;     // per line: max over the samples of |P(from,to)|
  std::vector<double> max_to;       // ... of |P(to,from)|
  // per line: the first time |theta - 2 pi k0| >= pi, or |theta - 2 pi k0| > pi/2 for 1 s after
  // having been inside pi/2 (docs/verification.md's slip rule; NaN: none)
  std::vector<double> slip_time;
  std::vector<double> crossing_time;  // per line: first time |theta - 2 pi k0| >= pi (NaN: none)
  std::vector<double> last_crossing;  // per line: last time round(theta / 2 pi) changed (NaN: none)
  std::vector<double> start_theta;  // per line angle at t = 0
  // Samples at the requested times: bus angles.
  std::vector<std::pair<double, std::vector<double>>> samples;
};

// RK4 with steps of at most `dt` (each piece in equal steps ending on its boundary), from `delta0`.
inline Trace integrate(const Model& model, const std::vector<Piece>& segments, std::vector<double> delta0, double dt,
                       const std::vector<double>& sample_times = {}) {
  const std::size_t n = delta0.size(), nl = model.lines.size();
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Trace tr;
  tr.max_from.assign(nl, 0.0);
  tr.max_to.assign(nl, 0.0);
  tr.slip_time.assign(nl, nan);
  tr.crossing_time.assign(nl, nan);
  tr.last_crossing.assign(nl, nan);
  std::vector<long> k0(nl), branch(nl);
  std::vector<bool> been_inside(nl, false);
  std::vector<double> outside_since(nl, -1.0);
  std::vector<double>& y = delta0;
  const auto observe = [&](double t) {
    for (std::size_t l = 0; l < nl; ++l) {
      const double theta = y[model.lines[l].from] - y[model.lines[l].to];
      const auto [pf, pt] = model.flows(l, theta);
      tr.max_from[l] = std::max(tr.max_from[l], std::abs(pf));
      tr.max_to[l] = std::max(tr.max_to[l], std::abs(pt));
      const double from_start = std::abs(theta - kTwoPi * static_cast<double>(k0[l]));
      if (from_start > std::numbers::pi / 2.0) {
        if (outside_since[l] < 0.0 && been_inside[l]) outside_since[l] = t;
      } else {
        been_inside[l] = true;
        outside_since[l] = -1.0;
      }
      if (std::isnan(tr.crossing_time[l]) && from_start >= std::numbers::pi) tr.crossing_time[l] = t;
      const bool dwelt = outside_since[l] >= 0.0 && t - outside_since[l] >= 1.0;
      if (std::isnan(tr.slip_time[l]) && (from_start >= std::numbers::pi || dwelt)) tr.slip_time[l] = t;
      const long b = std::lround(theta / kTwoPi);
      if (b != branch[l]) tr.last_crossing[l] = t;
      branch[l] = b;
    }
  };
  for (std::size_t l = 0; l < nl; ++l) {
    const double theta = y[model.lines[l].from] - y[model.lines[l].to];
    tr.start_theta.push_back(theta);
    k0[l] = branch[l] = std::lround(theta / kTwoPi);
  }
  observe(0.0);
  std::size_t next_sample = 0;
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (const Piece& piece : segments) {
    const auto steps = static_cast<long>(std::ceil((piece.t1 - piece.t0) / dt));
    const double h = (piece.t1 - piece.t0) / static_cast<double>(steps);
    for (long i = 0; i < steps; ++i) {
      const double t = piece.t0 + h * static_cast<double>(i);
      while (next_sample < sample_times.size() && sample_times[next_sample] <= t + 0.5 * h) {
        tr.samples.emplace_back(sample_times[next_sample], y);
        ++next_sample;
      }
      model.rate(y, piece.net_injection, k1);
      for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + 0.5 * h * k1[s];
      model.rate(tmp, piece.net_injection, k2);
      for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + 0.5 * h * k2[s];
      model.rate(tmp, piece.net_injection, k3);
      for (std::size_t s = 0; s < n; ++s) tmp[s] = y[s] + h * k3[s];
      model.rate(tmp, piece.net_injection, k4);
      for (std::size_t s = 0; s < n; ++s) y[s] += h / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]);
      observe(t + h);
    }
  }
  for (; next_sample < sample_times.size(); ++next_sample) tr.samples.emplace_back(sample_times[next_sample], y);
  tr.delta = y;
  model.rate(y, segments.back().net_injection, tr.omega);
  return tr;
}

// The steady state of constant inputs, by integrating from zero angles for `settle` s (the stable
// equilibrium the tool's Newton start finds on these small networks).
inline std::vector<double> settle(const Model& model, const std::vector<double>& net_injection, double settle_time,
                                  double dt) {
  const std::vector<Piece> one{{0.0, settle_time, net_injection}};
  return integrate(model, one, std::vector<double>(net_injection.size(), 0.0), dt).delta;
}

}  // namespace cedplan::testing::reference
