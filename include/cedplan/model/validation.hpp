#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"

namespace cedplan {

// Which element of a network a problem is about; the io layer maps it to a file position.
struct ElementRef {
  enum class Kind { Network, Bus, Line, Scenario } kind = Kind::Network;
  std::size_t index = 0;  // bus / line / scenario position (ignored for Network)
};

// A semantic problem: `what` is wrong with `key` of `element`; `expected` says the rule.
struct ModelProblem {
  ElementRef element;
  std::string key;
  std::string what;
  std::string expected;
  // A bus whose parameters the check also read (the range of a scenario input): the loader
  // drops the problem while that bus has errors of its own (its values may be defaults).
  std::optional<BusIndex> bus = std::nullopt;
};

// Semantic checks of SPEC §10 / issue 2 that a schema cannot express (unique ids, existing
// references, connectivity, 0 < pmax < C, R > 0, D' > 0 at network buses, ranges ordered, ...).
// Returns every problem found, in element order; empty when the network is valid.
[[nodiscard]] std::vector<ModelProblem> checkNetwork(const Network& network);

// SPEC §3: every scenario input inside the expected operating range of its bus (P_Ref in
// [pg_min, pg_max], P0_L in [0, pl_max]; inputsOutsideRange in scenario_range.hpp). Kept apart
// from checkNetwork: the loader refuses these problems, or, asked to (--allow-outside-range),
// reports them as warnings and loads the network, whose outside scenarios are then marked.
// The key of each is the value's place in the scenario: `initial.pref.<bus id>`,
// `steps[<k>].pload.<bus id>`.
[[nodiscard]] std::vector<ModelProblem> checkScenarioRanges(const Network& network);

}  // namespace cedplan
