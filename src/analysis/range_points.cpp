#include "cedplan/analysis/range_points.hpp"

#include <numeric>
#include <random>

namespace cedplan {

namespace {

constexpr double kStressCapacityScale = 2.0;

// Move every bus toward the side of its box that reduces the imbalance beyond what the grid
// may absorb, by the same fraction of its available slack. Returns false when the box cannot
// balance (then the range itself admits no balanced point).
bool rebalance(const Network& network, Injections& x) {
  const double allowed = gridLimit(network);
  double total = 0.0;
  for (std::size_t b = 0; b < network.numBuses(); ++b) total += x.pref[b] - x.pload[b];
  if (std::abs(total) <= allowed) return true;
  const double imbalance = total > 0 ? total - allowed : total + allowed;
  double slack = 0.0;
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    slack += imbalance > 0 ? (x.pref[b] - bus.pg_min) + (bus.pl_max - x.pload[b])
                           : (bus.pg_max - x.pref[b]) + x.pload[b];
  }
  if (slack < std::abs(imbalance)) return false;
  const double f = std::abs(imbalance) / slack;
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    if (imbalance > 0) {
      x.pref[b] -= f * (x.pref[b] - bus.pg_min);
      x.pload[b] += f * (bus.pl_max - x.pload[b]);
    } else {
      x.pref[b] += f * (bus.pg_max - x.pref[b]);
      x.pload[b] -= f * x.pload[b];
    }
  }
  return true;
}

Injections zeroInputs(const Network& network) {
  return {std::vector<double>(network.numBuses(), 0.0), std::vector<double>(network.numBuses(), 0.0)};
}

}  // namespace

double gridLimit(const Network& network) {
  const auto grid = network.infiniteBus();
  if (!grid) return 0.0;
  double limit = 0.0;
  for (const Incidence& inc : network.incident(*grid)) limit += network.line(inc.line).pmax;
  return limit;
}

Injections midRangePoint(const Network& network) {
  Injections x = zeroInputs(network);
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    x.pref[b] = 0.5 * (bus.pg_min + bus.pg_max);
    x.pload[b] = 0.5 * bus.pl_max;
  }
  rebalance(network, x);
  return x;
}

StressPoints lineStressPoints(const Network& network, const Progress& stop) {
  StressPoints out;
  // Rows at 2C keep circulations bounded on meshes while letting the point of the range that
  // demands more than a line can carry (a real stress for plain droop) be found; with rows at C
  // such points would sit exactly at the capacity, a marginal case for every verdict.
  FlowRelaxation relaxation(network, KeyLineSet(network.numLines()),
                            {.capacity_rows = true, .capacity_scale = kStressCapacityScale,
                             .grid_limit = gridLimit(network), .angle_law = false, .angle_domains = {}});
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    if (stop.stopRequested()) {
      out.stopped = true;
      break;
    }
    const LineIndex line{l};
    for (const int sense : {+1, -1}) {
      FlowExtreme extreme = relaxation.extremeFlow(line, sense);
      if (extreme.status == LpStatus::Unbounded) continue;
      if (extreme.status != LpStatus::Optimal) {
        out.problems.push_back((sense > 0 ? "max-flow " : "min-flow ") + network.line(line).id + ": " +
                               extreme.message);
        continue;
      }
      out.points.push_back({(sense > 0 ? "max-flow " : "min-flow ") + network.line(line).id, std::move(extreme.point)});
    }
  }
  return out;
}

std::vector<RangePoint> randomRangePoints(const Network& network, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<RangePoint> points;
  // A balanced point exists iff the box allows one; give up after many rejections.
  for (std::size_t attempts = 0; points.size() < count && attempts < 100 * count + 100; ++attempts) {
    Injections x = zeroInputs(network);
    for (std::size_t b = 0; b < network.numBuses(); ++b) {
      const Bus& bus = network.bus(BusIndex{b});
      if (bus.kind == BusKind::Infinite) continue;
      x.pref[b] = bus.pg_min + (bus.pg_max - bus.pg_min) * unit(rng);
      x.pload[b] = bus.pl_max * unit(rng);
    }
    if (rebalance(network, x)) points.push_back({"sample " + std::to_string(points.size() + 1), std::move(x)});
  }
  return points;
}

Scenario stepScenario(const std::string& name, const Injections& from, const Injections& to, double at,
                      double duration) {
  Scenario s;
  s.name = name;
  s.duration = duration;
  ScenarioStep step;
  step.at = at;
  for (std::size_t b = 0; b < from.pref.size(); ++b) {
    s.initial.pref.emplace_back(BusIndex{b}, from.pref[b]);
    s.initial.pload.emplace_back(BusIndex{b}, from.pload[b]);
    step.change.pref.emplace_back(BusIndex{b}, to.pref[b]);
    step.change.pload.emplace_back(BusIndex{b}, to.pload[b]);
  }
  s.steps.push_back(std::move(step));
  return s;
}

}  // namespace cedplan
