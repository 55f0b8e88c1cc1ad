#include "support/brute_force_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace cedplan::testing {

namespace {

std::vector<double> injectionsOf(const Network& network, const Injections& inputs, double& delta_omega_com) {
  const std::size_t n = network.numBuses();
  std::vector<double> a(n, 0.0);
  const auto grid = network.infiniteBus();
  delta_omega_com = 0.0;
  if (!grid) {
    double generation_minus_load = 0.0;
    double total_damping = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      generation_minus_load += inputs.pref[k] - inputs.pload[k];
      total_damping += damping(network.bus(BusIndex{k}));
    }
    delta_omega_com = generation_minus_load / total_damping;
  }
  double sum_others = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (grid && grid->value() == k) continue;
    a[k] = inputs.pref[k] - inputs.pload[k] - damping(network.bus(BusIndex{k})) * delta_omega_com;
    sum_others += a[k];
  }
  if (grid) a[grid->value()] = -sum_others;
  return a;
}

}  // namespace

BruteForceCuts bruteForceCuts(const Network& network, const Injections& inputs, double zero_imbalance) {
  const std::size_t n = network.numBuses();
  if (n == 0 || n > 20) throw std::invalid_argument("bruteForceCuts: 1..20 buses");
  BruteForceCuts result;
  result.injections = injectionsOf(network, inputs, result.delta_omega_com);
  result.min_ratio = std::numeric_limits<double>::infinity();

  // Bus 0 stays outside S; every nonempty S of the other buses is one cut.
  const std::uint32_t count = std::uint32_t{1} << (n - 1);
  for (std::uint32_t mask = 1; mask < count; ++mask) {
    const auto inside = [&](BusIndex b) { return b.value() != 0 && ((mask >> (b.value() - 1)) & 1u) != 0; };
    double imbalance = 0.0;
    for (std::size_t k = 1; k < n; ++k)
      if (inside(BusIndex{k})) imbalance += result.injections[k];
    double capacity = 0.0;
    for (std::size_t l = 0; l < network.numLines(); ++l) {
      const Line& line = network.line(LineIndex{l});
      if (inside(line.from) != inside(line.to)) capacity += network.capacity(LineIndex{l});
    }
    result.max_excess = std::max(result.max_excess, std::abs(imbalance) - capacity);
    if (std::abs(imbalance) > zero_imbalance) result.min_ratio = std::min(result.min_ratio, capacity / std::abs(imbalance));
    ++result.cuts_examined;
  }
  return result;
}

double cutImbalance(const std::vector<double>& a, const std::vector<BusIndex>& buses) {
  double sum = 0.0;
  for (const BusIndex b : buses) sum += a[b.value()];
  return sum;
}

std::vector<LineIndex> crossingLines(const Network& network, const std::vector<BusIndex>& buses) {
  std::vector<bool> inside(network.numBuses(), false);
  for (const BusIndex b : buses) inside[b.value()] = true;
  std::vector<LineIndex> lines;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.line(LineIndex{l});
    if (inside[line.from.value()] != inside[line.to.value()]) lines.push_back(LineIndex{l});
  }
  return lines;
}

double cutCapacity(const Network& network, const std::vector<BusIndex>& buses) {
  double sum = 0.0;
  for (const LineIndex l : crossingLines(network, buses)) sum += network.capacity(l);
  return sum;
}

}  // namespace cedplan::testing
