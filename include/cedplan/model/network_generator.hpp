#pragma once
// Candidate topologies for sweeps (`cedplan generate`): random trees and meshes over a bus set,
// with parameters in the ranges of the dissertation's examples. Deterministic for a seed.
#include <cstdint>
#include <string>

#include "cedplan/model/network.hpp"

namespace cedplan {

struct NetworkGeneratorOptions {
  std::size_t buses = 30;
  std::size_t extra_lines = 0;         // lines beyond a spanning tree (0 = radial)
  double network_bus_fraction = 0.1;   // share of passive buses (no inverter)
  bool infinite_bus = false;           // bus 1 is a stiff grid connection
  double droop_gain = 0.3141592653589793;  // R at every inverter, rad/s per p.u.
  double pmax_fraction_min = 0.6;      // pmax drawn in [min, max] * B*V*V
  double pmax_fraction_max = 0.9;
};

// Problems with the options (e.g. more extra lines than a simple graph allows); empty if none.
[[nodiscard]] std::vector<std::string> generatorOptionProblems(const NetworkGeneratorOptions& options);

// A connected network: a random recursive tree (each bus attached to a uniformly chosen earlier
// one) plus `extra_lines` distinct random chords; named "<prefix>-<seed>".
[[nodiscard]] Network generateNetwork(const NetworkGeneratorOptions& options, std::uint64_t seed,
                                      const std::string& prefix = "generated");

}  // namespace cedplan
