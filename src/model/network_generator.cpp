#include "cedplan/model/network_generator.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace cedplan {

std::vector<OptionProblem> generatorOptionProblems(const NetworkGeneratorOptions& o) {
  std::vector<OptionProblem> problems = optionProblems(o);
  const std::size_t chords = o.buses < 2 ? 0 : o.buses * (o.buses - 1) / 2 - (o.buses - 1);
  if (o.extra_lines > chords)
    problems.push_back({"extra_lines", std::to_string(o.extra_lines),
                        "extra_lines <= " + std::to_string(chords) + " (a simple graph on " + std::to_string(o.buses) +
                            " buses)"});
  if (o.pmax_fraction_min > o.pmax_fraction_max)
    problems.push_back({"pmax_fraction_min", optionValueText(o.pmax_fraction_min),
                        "pmax_fraction_min <= pmax_fraction_max = " + optionValueText(o.pmax_fraction_max)});
  return problems;
}

Network generateNetwork(const NetworkGeneratorOptions& o, std::uint64_t seed, const std::string& prefix) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };

  std::vector<Bus> buses(o.buses);
  for (std::size_t b = 0; b < o.buses; ++b) {
    Bus& bus = buses[b];
    bus.id = std::to_string(b + 1);
    if (o.infinite_bus && b == 0) {
      bus.kind = BusKind::Infinite;
      bus.pg_min = -std::numeric_limits<double>::infinity();
      bus.pg_max = std::numeric_limits<double>::infinity();
      continue;
    }
    bus.pl_max = between(0.1, 0.6);
    if (unit(rng) < o.network_bus_fraction) {
      bus.kind = BusKind::Network;
      bus.load_damping = 0.01;
    } else {
      bus.kind = BusKind::Inverter;
      bus.droop_gain = o.droop_gain;
      bus.load_damping = 0.001;
      bus.pg_min = -between(0.0, 0.3);
      bus.pg_max = between(0.3, 1.0);
    }
  }
  std::vector<Line> lines;
  std::set<std::pair<std::size_t, std::size_t>> used;
  const auto add = [&](std::size_t a, std::size_t b) {
    if (a == b || !used.insert(std::minmax(a, b)).second) return false;
    Line line;
    line.from = BusIndex{a};
    line.to = BusIndex{b};
    line.id = buses[a].id + "-" + buses[b].id;
    line.susceptance = between(8.0, 20.0);
    line.pmax = line.susceptance * between(o.pmax_fraction_min, o.pmax_fraction_max);
    lines.push_back(line);
    return true;
  };
  for (std::size_t b = 1; b < o.buses; ++b) add(std::uniform_int_distribution<std::size_t>(0, b - 1)(rng), b);
  for (std::size_t added = 0; added < o.extra_lines;) {
    const std::size_t a = std::uniform_int_distribution<std::size_t>(0, o.buses - 1)(rng);
    const std::size_t b = std::uniform_int_distribution<std::size_t>(0, o.buses - 1)(rng);
    if (add(std::min(a, b), std::max(a, b))) ++added;
  }
  return Network(prefix + "-" + std::to_string(seed), std::move(buses), std::move(lines));
}

}  // namespace cedplan
