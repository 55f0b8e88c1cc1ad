#include "support/generators.hpp"

#include <limits>
#include <set>
#include <string>
#include <utility>

namespace cedplan::testing {

Network randomNetwork(const GeneratorOptions& options, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t n = options.num_buses;

  std::vector<Bus> buses(n);
  for (std::size_t b = 0; b < n; ++b) {
    Bus& bus = buses[b];
    bus.id = std::to_string(b + 1);
    bus.voltage = 0.95 + 0.1 * unit(rng);
    if (options.with_infinite_bus && b == 0) {
      bus.kind = BusKind::Infinite;
      bus.pg_min = -std::numeric_limits<double>::infinity();
      bus.pg_max = std::numeric_limits<double>::infinity();
      bus.pl_max = 0.0;
      continue;
    }
    const bool passive = b > 0 && unit(rng) < options.network_bus_fraction;
    bus.pl_max = 2.0 * unit(rng);
    if (passive) {
      bus.kind = BusKind::Network;
      bus.load_damping = 0.005 + 0.02 * unit(rng);
      bus.pg_min = bus.pg_max = 0.0;
    } else {
      bus.kind = BusKind::Inverter;
      bus.droop_gain = 0.1 + 0.5 * unit(rng);
      bus.load_damping = 0.001 * unit(rng);
      bus.pg_min = -1.0 * unit(rng);
      bus.pg_max = bus.pg_min + 2.0 * unit(rng);
    }
  }

  std::vector<Line> lines;
  std::set<std::pair<std::size_t, std::size_t>> used;
  const auto add_line = [&](std::size_t a, std::size_t b) {
    const auto key = std::minmax(a, b);
    if (a == b || used.count(key) != 0) return false;
    used.insert(key);
    Line line;
    line.from = BusIndex{a};
    line.to = BusIndex{b};
    line.id = buses[a].id + "-" + buses[b].id;
    line.susceptance = 0.5 + 4.5 * unit(rng);
    const double capacity = line.susceptance * buses[a].voltage * buses[b].voltage;
    line.pmax = capacity * (0.2 + 0.75 * unit(rng));
    lines.push_back(line);
    return true;
  };
  // Random spanning tree: attach each bus to a random earlier one, random direction.
  for (std::size_t b = 1; b < n; ++b) {
    const std::size_t parent = std::uniform_int_distribution<std::size_t>(0, b - 1)(rng);
    if (unit(rng) < 0.5) add_line(parent, b); else add_line(b, parent);
  }
  const std::size_t max_lines = n * (n - 1) / 2;
  for (std::size_t added = 0; added < options.extra_lines && lines.size() < max_lines;) {
    const std::size_t a = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    const std::size_t b = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    if (add_line(a, b)) ++added;
  }
  return Network("random-" + std::to_string(seed), std::move(buses), std::move(lines));
}

Injections randomInjections(const Network& network, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Injections inputs{std::vector<double>(network.numBuses(), 0.0),
                    std::vector<double>(network.numBuses(), 0.0)};
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    if (bus.kind == BusKind::Infinite) continue;
    inputs.pref[b] = bus.pg_min + (bus.pg_max - bus.pg_min) * unit(rng);
    inputs.pload[b] = bus.pl_max * unit(rng);
  }
  return inputs;
}

}  // namespace cedplan::testing
