#include "cedplan/analysis/sync_conditions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cedplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// max over |t| <= gamma of |alpha t - sin t| (odd: t >= 0 suffices). h(t) = alpha t - sin t has
// h(0) = 0, decreases until t* = arccos(alpha) and increases after.
double splittingError(double alpha, double gamma) {
  const double t_star = std::min(std::acos(std::clamp(alpha, -1.0, 1.0)), gamma);
  const double low = alpha * t_star - std::sin(t_star);
  const double high = alpha * gamma - std::sin(gamma);
  return std::max({-low, high, 0.0});
}

double thresholdAt(double p, double alpha, double gamma) { return alpha * gamma - p * splittingError(alpha, gamma); }

}  // namespace

double SyncConditions::dcbMargin() const { return dcb_value > 0.0 ? 1.0 / dcb_value : kInf; }
double SyncConditions::cutsetMargin() const { return dcb_value > 0.0 ? cutset_threshold / dcb_value : kInf; }

std::vector<double> dcAngleWeights(const Network& network, const Ptdf& ptdf, LineIndex line) {
  const std::size_t n = network.numBuses();
  const std::size_t l = line.value();
  const double c = network.capacity(line);
  std::vector<double> w(n, 0.0);
  const bool grid = network.infiniteBus().has_value();
  double shared = 0.0;  // sum_k PTDF(l, k) D_k / sum D: the flow of the frequency shift's share
  if (!grid) {
    double total = 0.0;
    for (std::size_t k = 0; k < n; ++k) total += damping(network.bus(BusIndex{k}));
    for (std::size_t k = 0; k < n; ++k) shared += ptdf.at(l, k) * damping(network.bus(BusIndex{k})) / total;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (network.bus(BusIndex{k}).kind == BusKind::Infinite) continue;
    w[k] = (ptdf.at(l, k) - shared) / c;
  }
  return w;
}

// Fixed point of psi -> (x + P(alpha psi - sin psi)) / alpha on the cutset space, ball of radius gamma
// (docs/audit.md §3, after Jafarpour & Bullo 2019).
CutsetThreshold cutsetThreshold(double p) {
  p = std::max(p, 1.0);
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  constexpr double kGammaMax = kHalfPi * (1.0 - 1e-9);  // strictly inside the principal region
  CutsetThreshold best{0.0, 1.0, 0.0};
  double a_lo = 1e-3, a_hi = 1.0, g_lo = 0.0, g_hi = kGammaMax;
  for (int round = 0; round < 3; ++round) {
    constexpr int kSteps = 200;
    for (int i = 0; i <= kSteps; ++i) {
      const double alpha = a_lo + (a_hi - a_lo) * i / kSteps;
      if (!(alpha > 0.0)) continue;
      for (int j = 0; j <= kSteps; ++j) {
        const double gamma = g_lo + (g_hi - g_lo) * j / kSteps;
        const double v = thresholdAt(p, alpha, gamma);
        if (v > best.value) best = {v, alpha, gamma};
      }
    }
    const double da = (a_hi - a_lo) / 20.0, dg = (g_hi - g_lo) / 20.0;
    a_lo = std::max(1e-6, best.alpha - da);
    a_hi = std::min(1.0, best.alpha + da);
    g_lo = std::max(0.0, best.gamma - dg);
    g_hi = std::min(kGammaMax, best.gamma + dg);
  }
  return best;
}

double cutsetProjectionNorm(const Network& network, const Ptdf& ptdf) {
  double norm = 0.0;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const double cl = network.capacity(LineIndex{l});
    double row = 0.0;
    for (std::size_t m = 0; m < network.numLines(); ++m) {
      const Line& line = network.line(LineIndex{m});
      row += std::abs(ptdf.at(l, line.from.value()) - ptdf.at(l, line.to.value())) * network.capacity(LineIndex{m}) / cl;
    }
    norm = std::max(norm, row);
  }
  return norm;
}

// DCB condition (Dörfler, Chertkov, Bullo 2013) and the cutset-projection test over the input box.
SyncConditions syncConditionsOverRange(const Network& network, const Ptdf& ptdf) {
  SyncConditions result;
  const std::size_t n = network.numBuses();
  std::vector<double> corner(n, 0.0);
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const std::vector<double> w = dcAngleWeights(network, ptdf, LineIndex{l});
    double hi = 0.0, lo = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::optional<InjectionBox> box = injectionBox(network.bus(BusIndex{k}));
      if (!box) continue;
      hi += std::max(w[k] * box->min, w[k] * box->max);
      lo += std::min(w[k] * box->min, w[k] * box->max);
    }
    const double value = std::max(hi, -lo);
    if (l == 0 || value > result.dcb_value) {
      result.dcb_value = value;
      result.dcb_line = LineIndex{l};
      const int sense = hi >= -lo ? 1 : -1;
      for (std::size_t k = 0; k < n; ++k) {
        const std::optional<InjectionBox> box = injectionBox(network.bus(BusIndex{k}));
        corner[k] = !box ? 0.0 : (sense * w[k] >= 0.0 ? box->max : box->min);
      }
    }
  }
  result.dcb_corner = inputsForInjections(network, corner);
  result.projection_norm = network.numLines() == 0 ? 1.0 : cutsetProjectionNorm(network, ptdf);
  const CutsetThreshold t = cutsetThreshold(result.projection_norm);
  result.cutset_threshold = t.value;
  result.cutset_alpha = t.alpha;
  result.cutset_gamma = t.gamma;
  result.available = true;
  return result;
}

}  // namespace cedplan
