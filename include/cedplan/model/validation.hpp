#pragma once
#include <cstddef>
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
};

// Semantic checks of SPEC §10 / issue 2 that a schema cannot express (unique ids, existing
// references, connectivity, 0 < pmax < C, R > 0, D' > 0 at network buses, ranges ordered, ...).
// Returns every problem found, in element order; empty when the network is valid.
[[nodiscard]] std::vector<ModelProblem> checkNetwork(const Network& network);

}  // namespace cedplan
