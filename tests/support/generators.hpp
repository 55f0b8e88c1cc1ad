#pragma once
// Random networks for property tests: trees and meshes with ranges that satisfy every
// semantic check of checkNetwork() (connected, 0 < pmax < C, R > 0, D' > 0 at network buses).
#include <cstdint>
#include <random>

#include "cedplan/model/network.hpp"

namespace cedplan::testing {

struct GeneratorOptions {
  std::size_t num_buses = 6;
  std::size_t extra_lines = 0;        // lines beyond a spanning tree (0 = radial)
  double network_bus_fraction = 0.2;  // share of passive network buses
  bool with_infinite_bus = false;     // make bus 0 an infinite bus
};

// Deterministic for a given seed.
[[nodiscard]] Network randomNetwork(const GeneratorOptions& options, std::uint64_t seed);

// A random operating point inside the range box: P_Ref in [pg_min, pg_max], P0_L in [0, pl_max]
// (infinite buses get 0).
[[nodiscard]] Injections randomInjections(const Network& network, std::mt19937_64& rng);

}  // namespace cedplan::testing
