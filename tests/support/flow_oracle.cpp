#include "support/flow_oracle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "cedplan/analysis/flow_bounds.hpp"

namespace cedplan::testing {

namespace {
constexpr double kBalanceTolerance = 1e-12;  // p.u., residual imbalance accepted after repair

double sampleIn(double low, double high, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> corner(0, 2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  switch (corner(rng)) {
    case 0: return low;
    case 1: return high;
    default: return low + (high - low) * unit(rng);
  }
}
}  // namespace

std::optional<std::vector<double>> sampleBalancedInjections(const Network& network, std::mt19937_64& rng) {
  const std::size_t n = network.numBuses();
  std::vector<double> pg(n, 0.0);
  std::vector<double> pl(n, 0.0);
  double imbalance = 0.0;
  for (std::size_t b = 0; b < n; ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    pg[b] = sampleIn(bus.pg_min, bus.pg_max, rng);
    pl[b] = sampleIn(0.0, bus.pl_max, rng);
    imbalance += pg[b] - pl[b];
  }
  std::vector<double> injection(n);
  if (const auto grid = network.infiniteBus()) {
    for (std::size_t b = 0; b < n; ++b) injection[b] = pg[b] - pl[b];
    injection[grid->value()] = -imbalance;
    return injection;
  }
  // Repair the imbalance by moving buses within their boxes, in random order.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  for (const std::size_t b : order) {
    const Bus& bus = network.bus(BusIndex{b});
    if (imbalance > 0) {
      const double down = std::min(imbalance, pg[b] - bus.pg_min);
      pg[b] -= down;
      imbalance -= down;
      const double up = std::min(imbalance, bus.pl_max - pl[b]);
      pl[b] += up;
      imbalance -= up;
    } else {
      const double up = std::min(-imbalance, bus.pg_max - pg[b]);
      pg[b] += up;
      imbalance += up;
      const double down = std::min(-imbalance, pl[b]);
      pl[b] -= down;
      imbalance += down;
    }
  }
  if (std::abs(imbalance) > kBalanceTolerance) return std::nullopt;
  for (std::size_t b = 0; b < n; ++b) injection[b] = pg[b] - pl[b];
  return injection;
}

std::vector<double> treeFlows(const Network& network, const std::vector<double>& injection) {
  const std::size_t n = network.numBuses();
  const BusIndex root = network.infiniteBus().value_or(BusIndex{0});
  std::vector<std::size_t> order{root.value()};
  std::vector<std::optional<LineIndex>> parent_line(n);
  std::vector<bool> seen(n, false);
  seen[root.value()] = true;
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (const Incidence& inc : network.incident(BusIndex{order[i]})) {
      if (seen[inc.neighbor.value()]) continue;
      seen[inc.neighbor.value()] = true;
      parent_line[inc.neighbor.value()] = inc.line;
      order.push_back(inc.neighbor.value());
    }
  }
  std::vector<double> subtree(injection);
  std::vector<double> flows(network.numLines(), 0.0);
  for (std::size_t i = order.size(); i-- > 1;) {
    const std::size_t child = order[i];
    const LineIndex l = *parent_line[child];
    const BusIndex up = network.otherEnd(l, BusIndex{child});
    subtree[up.value()] += subtree[child];
    flows[l.value()] = network.line(l).from.value() == child ? subtree[child] : -subtree[child];
  }
  return flows;
}

bool formsSimpleCycle(const Network& network, const std::vector<LineIndex>& lines) {
  if (lines.empty()) return false;
  // Start at the end of the first line that is not shared with the second (any end if one line).
  const Line& first = network.line(lines.front());
  BusIndex start = first.from;
  if (lines.size() > 1) {
    const Line& second = network.line(lines[1]);
    if (first.from == second.from || first.from == second.to) start = first.to;
  }
  std::vector<bool> visited(network.numBuses(), false);
  std::vector<bool> used(network.numLines(), false);
  BusIndex at = start;
  for (const LineIndex l : lines) {
    const Line& line = network.line(l);
    if (used[l.value()] || visited[at.value()]) return false;
    if (line.from != at && line.to != at) return false;
    used[l.value()] = true;
    visited[at.value()] = true;
    at = network.otherEnd(l, at);
  }
  return at == start;
}

KeyLineSet randomKeySet(std::size_t num_lines, double probability, std::mt19937_64& rng) {
  std::bernoulli_distribution pick(probability);
  KeyLineSet set(num_lines);
  for (std::size_t l = 0; l < num_lines; ++l)
    if (pick(rng)) set.insert(LineIndex{l});
  return set;
}

std::vector<KeyLineSet> sortedBySizeThenLines(std::vector<KeyLineSet> sets) {
  std::sort(sets.begin(), sets.end(), [](const KeyLineSet& a, const KeyLineSet& b) {
    if (a.size() != b.size()) return a.size() < b.size();
    return a.lines() < b.lines();
  });
  return sets;
}

BruteForceSearch bruteForceSearch(const Network& network, BoundMethod method) {
  const std::size_t num_lines = network.numLines();
  const std::size_t count = std::size_t{1} << num_lines;
  const auto set_of = [&](std::size_t mask) {
    KeyLineSet set(num_lines);
    for (std::size_t l = 0; l < num_lines; ++l)
      if ((mask >> l) & 1U) set.insert(LineIndex{l});
    return set;
  };
  std::vector<bool> ok(count);
  for (std::size_t mask = 0; mask < count; ++mask)
    ok[mask] = boundLineFlows(network, set_of(mask), method).satisficing;
  BruteForceSearch result;
  for (std::size_t mask = 0; mask < count; ++mask) {
    if (!ok[mask]) continue;
    result.satisficing.push_back(set_of(mask));
    bool reducible = false;
    for (std::size_t l = 0; l < num_lines; ++l)
      if (((mask >> l) & 1U) && ok[mask & ~(std::size_t{1} << l)]) reducible = true;
    if (!reducible) result.irreducible.push_back(set_of(mask));
  }
  std::size_t smallest = std::numeric_limits<std::size_t>::max();
  for (const auto& s : result.irreducible) smallest = std::min(smallest, s.size());
  for (const auto& s : result.irreducible)
    if (s.size() == smallest) result.minimal.push_back(s);
  result.satisficing = sortedBySizeThenLines(std::move(result.satisficing));
  result.irreducible = sortedBySizeThenLines(std::move(result.irreducible));
  result.minimal = sortedBySizeThenLines(std::move(result.minimal));
  return result;
}

}  // namespace cedplan::testing
