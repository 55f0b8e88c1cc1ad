#pragma once
// An independent integration of the droop / CED network ODE for the Chapter 4 and Chapter 6
// reproductions: the model written again from the equations (SPEC §2: eqs. (2), (7), (137)-(139),
// the lossy flow of eq. (1); the all-incident-line law of eq. (51) as restated in
// docs/file-format.md), integrated by backward Euler with Newton (finite-difference Jacobian,
// dense Gaussian elimination). It calls nothing of the library's dynamics or gains.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

namespace cedplan::testing::oracle {

enum class Law { Droop, Bounded, Barrier };

// The control at one end of a line: the gain that multiplies the flow measured there.
struct EndControl {
  Law law = Law::Droop;
  double limit = 0.0;      // the |P| it enforces (pmax, or the own-end target on a lossy line)
  double gamma_max = 1.0;  // Bounded
  double epsilon = 0.2;
  double c = 0.1;          // Barrier
};

struct OracleLine {
  std::size_t from = 0, to = 0;
  double b = 0.0, g = 0.0;
  EndControl at_from, at_to;
};

struct OracleBus {
  double d = 1.0;          // 1/R + D'
  bool infinite = false;   // angle fixed at 0
  double v = 1.0;
  double pref = 0.0, pload = 0.0;
};

struct OracleModel {
  std::vector<OracleBus> buses;
  std::vector<OracleLine> lines;

  // P(from,to) and P(to,from) at theta = delta_from - delta_to (eq. (1) / SPEC §2 lossy form).
  [[nodiscard]] std::pair<double, double> flows(const OracleLine& l, double theta) const {
    const double a = buses[l.from].v * buses[l.to].v;
    const double vf2 = buses[l.from].v * buses[l.from].v, vt2 = buses[l.to].v * buses[l.to].v;
    return {vf2 * l.g - a * (l.g * std::cos(theta) - l.b * std::sin(theta)),
            vt2 * l.g - a * (l.g * std::cos(theta) + l.b * std::sin(theta))};
  }

  // gamma at an end; nothing outside the barrier law's domain.
  [[nodiscard]] static std::optional<double> gain(const EndControl& c, double p) {
    const double x = std::abs(p);
    const double start = (1.0 - c.epsilon) * c.limit;
    switch (c.law) {
      case Law::Droop: return 1.0;
      case Law::Bounded:  // eq. (138)
        return 1.0 + (c.gamma_max - 1.0) * std::clamp((x - start) / (c.epsilon * c.limit), 0.0, 1.0);
      case Law::Barrier:  // eq. (51), restated
        if (x <= start) return 1.0;
        if (x >= c.limit) return std::nullopt;
        return 1.0 + c.c * (x - start) / (c.limit - x);
    }
    return 1.0;
  }

  // d delta / dt of every bus (0 at an infinite bus), eq. (7) with the CED laws; false outside
  // a barrier's domain.
  bool rate(const std::vector<double>& delta, std::vector<double>& out) const {
    out.assign(buses.size(), 0.0);
    for (std::size_t k = 0; k < buses.size(); ++k) out[k] = buses[k].pref - buses[k].pload;
    for (const OracleLine& l : lines) {
      const auto [pf, pt] = flows(l, delta[l.from] - delta[l.to]);
      const auto gf = gain(l.at_from, pf), gt = gain(l.at_to, pt);
      if (!gf || !gt) return false;
      out[l.from] -= *gf * pf;
      out[l.to] -= *gt * pt;
    }
    for (std::size_t k = 0; k < buses.size(); ++k) out[k] = buses[k].infinite ? 0.0 : out[k] / buses[k].d;
    return true;
  }
};

// Solves a x = r in place (dense, partial pivoting); false if singular.
inline bool solveDense(std::vector<std::vector<double>> a, std::vector<double>& r) {
  const std::size_t n = r.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t p = c;
    for (std::size_t i = c + 1; i < n; ++i)
      if (std::abs(a[i][c]) > std::abs(a[p][c])) p = i;
    if (std::abs(a[p][c]) < 1e-300) return false;
    std::swap(a[p], a[c]);
    std::swap(r[p], r[c]);
    for (std::size_t i = c + 1; i < n; ++i) {
      const double f = a[i][c] / a[c][c];
      for (std::size_t j = c; j < n; ++j) a[i][j] -= f * a[c][j];
      r[i] -= f * r[c];
    }
  }
  for (std::size_t c = n; c-- > 0;) {
    for (std::size_t j = c + 1; j < n; ++j) r[c] -= a[c][j] * r[j];
    r[c] /= a[c][c];
  }
  return true;
}

struct Trajectory {
  bool ok = true;
  std::vector<double> time;
  std::vector<std::vector<double>> delta;  // per sample, every bus
  std::vector<double> max_abs_from, max_abs_to;  // per line, over every step
  std::vector<double> final_rate;
};

// One backward Euler step x+ = x + h f(x+), Newton from x (damped when an iterate leaves the
// barrier's domain).
inline bool backwardEulerStep(const OracleModel& m, std::vector<double>& x, double h) {
  const std::size_t n = x.size();
  std::vector<double> y = x, f, fp;
  for (int it = 0; it < 50; ++it) {
    if (!m.rate(y, f)) return false;
    std::vector<double> r(n);
    double norm = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = -(y[i] - x[i] - h * f[i]);
      norm = std::max(norm, std::abs(r[i]));
    }
    if (norm < 1e-13) break;
    std::vector<std::vector<double>> jac(n, std::vector<double>(n, 0.0));
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<double> yp = y;
      const double e = 1e-7 * std::max(1.0, std::abs(y[j]));
      yp[j] += e;
      if (!m.rate(yp, fp)) {
        yp[j] = y[j] - e;
        if (!m.rate(yp, fp)) return false;
        for (std::size_t i = 0; i < n; ++i) jac[i][j] = (i == j ? 1.0 : 0.0) - h * (f[i] - fp[i]) / e;
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) jac[i][j] = (i == j ? 1.0 : 0.0) - h * (fp[i] - f[i]) / e;
    }
    if (!solveDense(jac, r)) return false;
    double step = 1.0;
    std::vector<double> trial(n);
    for (; step > 1e-6; step *= 0.5) {
      for (std::size_t i = 0; i < n; ++i) trial[i] = y[i] + step * r[i];
      if (m.rate(trial, fp)) break;
    }
    y = trial;
  }
  x = y;
  return true;
}

// From `delta0` under the piecewise-constant inputs: `steps` = (time, inputs applied from then).
struct InputStep {
  double at = 0.0;
  std::vector<double> pref, pload;
};
inline Trajectory integrate(OracleModel m, std::vector<double> delta, double duration, double h,
                            const std::vector<InputStep>& steps, double sample_every = 0.1) {
  Trajectory out;
  out.max_abs_from.assign(m.lines.size(), 0.0);
  out.max_abs_to.assign(m.lines.size(), 0.0);
  const auto record_peaks = [&](const std::vector<double>& d) {
    for (std::size_t l = 0; l < m.lines.size(); ++l) {
      const auto [pf, pt] = m.flows(m.lines[l], d[m.lines[l].from] - d[m.lines[l].to]);
      out.max_abs_from[l] = std::max(out.max_abs_from[l], std::abs(pf));
      out.max_abs_to[l] = std::max(out.max_abs_to[l], std::abs(pt));
    }
  };
  std::size_t next = 0;
  double t = 0.0, next_sample = 0.0;
  record_peaks(delta);
  while (t < duration - 1e-12) {
    while (next < steps.size() && steps[next].at <= t + 1e-12) {
      for (std::size_t k = 0; k < m.buses.size(); ++k) {
        m.buses[k].pref = steps[next].pref[k];
        m.buses[k].pload = steps[next].pload[k];
      }
      ++next;
    }
    double step = std::min(h, duration - t);
    if (next < steps.size()) step = std::min(step, steps[next].at - t);
    if (!backwardEulerStep(m, delta, step)) {
      out.ok = false;
      return out;
    }
    t += step;
    record_peaks(delta);
    if (t >= next_sample - 1e-12) {
      out.time.push_back(t);
      out.delta.push_back(delta);
      next_sample += sample_every;
    }
  }
  out.time.push_back(t);
  out.delta.push_back(delta);
  out.ok = m.rate(delta, out.final_rate);
  return out;
}

}  // namespace cedplan::testing::oracle
