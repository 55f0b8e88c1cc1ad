#pragma once
// Nonlinear witnesses of key lines (issue 12, docs/lp-method.md §6): for a line l, a point of the
// range whose cohesive plain-droop equilibrium loads l beyond its pmax while every other line
// stays within its own. Such a state satisfies every premise of the bound theorems with any key
// set that leaves l out (the other lines within pmax, the key lines' limits included), so every
// rigorous bound of l (Procedure 5.1, lp, kvl) is at least its flow: l is in every satisficing key
// set. A witness is evidence from the physics, not from a relaxation.
//
// The point is found from the angle-law relaxation with every other line keyed (|f_e| <= pmax_e):
// the range point where it loads l most, then the equilibrium there (Newton), then the relaxation
// again in a trust region round that state's angles (sequential LP), the other lines' limits
// narrowed where the state overloaded them.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/progress.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

struct KeyLineWitness {
  LineIndex line;
  double flow = 0.0;            // signed, from -> to, p.u., at the equilibrium
  double loading = 0.0;         // |flow| / pmax of the line
  double others_loading = 0.0;  // the largest |f| / pmax of every other line there
  std::optional<LineIndex> most_loaded_other;  // the line attaining others_loading (none: no other line carries flow)
  Injections point;             // the range point: P_Ref and P0_L per bus
  // loading > 1 with every other line within its pmax: the line is in every satisficing set.
  bool proves_needed = false;
};

struct KeyLineWitnessOptions {
  std::size_t threads = 1;
  std::size_t iterations = 8;  // equilibria per line and sense (sequential LP steps)
  // A stop request (or its deadline) skips the lines not started yet: they get no witness, and
  // every witness found stays valid.
  Progress stop;
};

// One entry per line of `lines`: nullopt when the relaxation cannot load the line past pmax with the
// others within theirs (then no witness exists: the bound proves it), or no cohesive equilibrium was
// found at the points tried. Lossless networks only (the bound theorems' model): empty otherwise.
[[nodiscard]] std::vector<std::optional<KeyLineWitness>> findKeyLineWitnesses(const Network& network,
                                                                              std::span<const LineIndex> lines,
                                                                              const KeyLineWitnessOptions& options = {});

// For a scalable search (or design's) with lp or kvl on a lossless network: the witnesses of every
// line, and the lines they prove needed set as `search`'s known forced lines of `network`. Returns
// the witnesses (one per line), or nothing when the search gains nothing from them. Within the
// search's time limit and stop request (lines not reached get no witness).
std::vector<std::optional<KeyLineWitness>> forceWitnessedLines(const Network& network, SearchOptions& search);

// The lines of `witnesses` that prove their line needed.
[[nodiscard]] std::vector<LineIndex> witnessedNeededLines(std::span<const std::optional<KeyLineWitness>> witnesses);

}  // namespace cedplan
