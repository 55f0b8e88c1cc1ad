#pragma once
// Candidate topologies for sweeps (`cedplan generate`): random trees and meshes over a bus set,
// with parameters in the ranges of the dissertation's examples. Deterministic for a seed.
#include <cstdint>
#include <string>

#include "cedplan/model/network.hpp"
#include "cedplan/model/options.hpp"

namespace cedplan {

struct NetworkGeneratorOptions {
  std::size_t buses = 30;
  std::size_t extra_lines = 0;         // lines beyond a spanning tree (0 = radial)
  double network_bus_fraction = 0.1;   // share of passive buses (no inverter)
  bool infinite_bus = false;           // bus 1 is a stiff grid connection
  double droop_gain = 0.3141592653589793;  // R at every inverter, rad/s per p.u.
  double pmax_fraction_min = 0.6;      // pmax drawn in [min, max] * B*V*V
  double pmax_fraction_max = 0.9;

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"buses", "Buses per network", OptionRule::atLeast(2)}, self.buses);
    visit(OptionInfo{"extra_lines", "Lines beyond a spanning tree (0 = radial)"}, self.extra_lines);
    visit(OptionInfo{"network_fraction", "Share of passive buses", OptionRule::halfOpen(0.0, 1.0)},
          self.network_bus_fraction);
    visit(OptionInfo{"infinite_bus", "Bus 1 is a stiff grid connection"}, self.infinite_bus);
    visit(OptionInfo{"droop_gain", "R at every inverter, rad/s per p.u.", OptionRule::positive(), false},
          self.droop_gain);
    visit(OptionInfo{"pmax_fraction_min", "Least pmax / (B*V*V)", OptionRule::openInterval(0.0, 1.0), false},
          self.pmax_fraction_min);
    visit(OptionInfo{"pmax_fraction_max", "Largest pmax / (B*V*V) (Lemma 3.4: pmax < B*V*V)",
                     OptionRule::openInterval(0.0, 1.0), false},
          self.pmax_fraction_max);
  }
};

// optionProblems(options) and the rules between them (no more extra lines than a simple graph
// allows; pmax_fraction_min <= pmax_fraction_max); empty if none.
[[nodiscard]] std::vector<OptionProblem> generatorOptionProblems(const NetworkGeneratorOptions& options);

// A connected network: a random recursive tree (each bus attached to a uniformly chosen earlier
// one) plus `extra_lines` distinct random chords; named "<prefix>-<seed>".
[[nodiscard]] Network generateNetwork(const NetworkGeneratorOptions& options, std::uint64_t seed,
                                      const std::string& prefix = "generated");

}  // namespace cedplan
