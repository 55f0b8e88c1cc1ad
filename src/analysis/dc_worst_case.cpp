#include "cedplan/analysis/dc_worst_case.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace cedplan {

namespace {

// Node of each bus in the DC model: every infinite bus is node 0 (the slack); without one, bus 0
// is the slack. Returns the node count.
std::size_t dcNodes(const Network& network, std::vector<std::size_t>& node_of_bus) {
  node_of_bus.assign(network.numBuses(), 0);
  const bool grid = network.infiniteBus().has_value();
  std::size_t next = grid ? 1 : 0;
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    if (network.bus(BusIndex{b}).kind == BusKind::Infinite) continue;
    node_of_bus[b] = next++;
  }
  return next;
}

}  // namespace

std::optional<Ptdf> computePtdf(const Network& network) {
  const std::size_t n = network.numBuses();
  const std::size_t m = network.numLines();
  if (n == 0) return std::nullopt;
  std::vector<std::size_t> node;
  const std::size_t nodes = dcNodes(network, node);
  Ptdf ptdf(m, n);
  if (nodes <= 1) return ptdf;  // one node: every line is inside it, no flow
  // Reduced Laplacian: node 0 (the slack) removed.
  using Sparse = Eigen::SparseMatrix<double>;
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t l = 0; l < m; ++l) {
    const Line& line = network.line(LineIndex{l});
    const double c = network.capacity(LineIndex{l});
    if (!(c > 0.0) || !std::isfinite(c)) return std::nullopt;
    const std::size_t a = node[line.from.value()];
    const std::size_t b = node[line.to.value()];
    if (a == b) continue;
    if (a > 0) entries.emplace_back(a - 1, a - 1, c);
    if (b > 0) entries.emplace_back(b - 1, b - 1, c);
    if (a > 0 && b > 0) {
      entries.emplace_back(a - 1, b - 1, -c);
      entries.emplace_back(b - 1, a - 1, -c);
    }
  }
  const auto size = static_cast<Eigen::Index>(nodes - 1);
  Sparse laplacian(size, size);
  laplacian.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Sparse> lu;
  lu.compute(laplacian);
  if (lu.info() != Eigen::Success) return std::nullopt;  // singular: not connected
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(size, size);
  const Eigen::MatrixXd x = lu.solve(identity);  // x(i, j): angle of node i+1 for 1 p.u. into node j+1
  if (lu.info() != Eigen::Success || !x.allFinite()) return std::nullopt;
  // A connected graph gives a nonsingular reduced Laplacian; a tiny pivot means it is not.
  const double check = (laplacian * x - identity).cwiseAbs().maxCoeff();
  if (!(check < 1e-6)) return std::nullopt;
  for (std::size_t l = 0; l < m; ++l) {
    const Line& line = network.line(LineIndex{l});
    const double c = network.capacity(LineIndex{l});
    const std::size_t a = node[line.from.value()];
    const std::size_t b = node[line.to.value()];
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t j = node[k];
      if (j == 0) continue;
      const double ta = a > 0 ? x(static_cast<Eigen::Index>(a - 1), static_cast<Eigen::Index>(j - 1)) : 0.0;
      const double tb = b > 0 ? x(static_cast<Eigen::Index>(b - 1), static_cast<Eigen::Index>(j - 1)) : 0.0;
      ptdf.at(l, k) = c * (ta - tb);
    }
  }
  return ptdf;
}

std::optional<InjectionBox> injectionBox(const Bus& bus) {
  if (bus.kind == BusKind::Infinite) return std::nullopt;
  return InjectionBox{bus.pg_min - bus.pl_max, bus.pg_max};
}

Injections inputsForInjections(const Network& network, const std::vector<double>& s) {
  Injections x{std::vector<double>(network.numBuses(), 0.0), std::vector<double>(network.numBuses(), 0.0)};
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    x.pref[b] = std::clamp(s[b], bus.pg_min, bus.pg_max);
    x.pload[b] = std::clamp(x.pref[b] - s[b], 0.0, bus.pl_max);
  }
  return x;
}

std::optional<BoxMaximum> maximizeOverBalancedBox(const Network& network, const std::vector<double>& c) {
  const std::size_t n = network.numBuses();
  const std::optional<BusIndex> grid = network.infiniteBus();
  BoxMaximum best{0.0, std::vector<double>(n, 0.0)};
  if (grid) {  // the slack takes any imbalance: each bus on its own
    double total = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::optional<InjectionBox> box = injectionBox(network.bus(BusIndex{k}));
      if (!box) continue;
      best.s[k] = c[k] >= 0.0 ? box->max : box->min;
      best.value += c[k] * best.s[k];
      total += best.s[k];
    }
    best.s[grid->value()] = -total;
    return best;
  }
  // Fractional knapsack: start every bus at its minimum, then raise the buses of the largest
  // coefficient first until sum s = 0; at most one bus ends strictly inside its box.
  double need = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const InjectionBox box = *injectionBox(network.bus(BusIndex{k}));
    best.s[k] = box.min;
    need -= box.min;
  }
  if (need < 0.0) return std::nullopt;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return c[i] > c[j]; });
  for (const std::size_t k : order) {
    if (need <= 0.0) break;
    const InjectionBox box = *injectionBox(network.bus(BusIndex{k}));
    const double raise = std::min(need, box.max - box.min);
    best.s[k] += raise;
    need -= raise;
  }
  // Not enough room upward: the balanced box is empty (up to rounding of the sums).
  if (need > 1e-9 * std::max(1.0, std::abs(need))) return std::nullopt;
  for (std::size_t k = 0; k < n; ++k) best.value += c[k] * best.s[k];
  return best;
}

DcWorstCase dcWorstCase(const Network& network, const Ptdf& ptdf) {
  DcWorstCase result;
  const std::size_t n = network.numBuses();
  std::vector<double> row(n);
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    for (std::size_t k = 0; k < n; ++k) row[k] = ptdf.at(l, k);
    std::optional<BoxMaximum> hi = maximizeOverBalancedBox(network, row);
    for (double& v : row) v = -v;
    std::optional<BoxMaximum> lo = maximizeOverBalancedBox(network, row);
    if (!hi || !lo) return DcWorstCase{};
    result.lines.push_back({hi->value, -lo->value, std::move(hi->s), std::move(lo->s)});
  }
  result.feasible = true;
  return result;
}

DcWorstCase dcWorstCase(const Network& network) {
  const std::optional<Ptdf> ptdf = computePtdf(network);
  if (!ptdf) return {};
  return dcWorstCase(network, *ptdf);
}

}  // namespace cedplan
