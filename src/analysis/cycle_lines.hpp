#pragma once
// Which lines lie on a cycle of the network graph (are not bridges), by Boost.Graph's
// biconnected components; Boost stays inside cycle_lines.cpp. Private to the analysis module:
// the angle-law relaxation (docs/lp-method.md §4) needs angle rows on these lines only, since a
// bridge's angle is free whatever the other lines do.
#include <vector>

#include "cedplan/model/network.hpp"

namespace cedplan::detail {

// Per line: true when the line lies on a cycle (parallel lines form one), false for a bridge.
[[nodiscard]] std::vector<bool> linesOnCycles(const Network& network);

}  // namespace cedplan::detail
