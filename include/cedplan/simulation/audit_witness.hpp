#pragma once
// The nonlinear witness of an audit (docs/audit.md §2): plain droop equilibria (damped Newton,
// only cohesive solutions count) at range points chosen to load each line most — the corner where
// the rigorous relaxation attains the line's bound, the DC worst-case corner, and blends of the
// two for the most loaded lines. Every equilibrium found raises the witness of every line it
// loads more: the witness is a real operating point of the range, a lower bound of the worst case.
#include <cstddef>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

struct WitnessOptions {
  std::size_t threads = 1;
  std::size_t refined_lines = 10;  // the most loaded lines also get blends of their two corners
};

// Fills LineAudit::witness* of `audit.lines`. Returns the number of equilibria found.
std::size_t addWitnesses(const Network& network, NetworkAudit& audit, const WitnessOptions& options = {});

}  // namespace cedplan
