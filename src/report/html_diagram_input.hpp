#pragma once
// The network diagram's input read from a run report: the topology block (or, for reports
// without one, the design's bounds and the first scenario's bus kinds), key lines, bounds, and
// the CED inverters with σ.
#include <optional>
#include <string>

#include "cedplan/report/network_diagram.hpp"
#include "html_json_access.hpp"

namespace cedplan::html {

[[nodiscard]] NetworkDiagramSpec diagramFromReport(const Json& run_report, const std::string& id,
                                                   const std::string& title);

// The same diagram with the Theorem 3.1 critical cut of one scenario entry, if it has one.
[[nodiscard]] std::optional<DiagramCut> criticalCut(const Json& scenario);

// σ(k): the bus at the other end of `line` from `bus`, or "?" when the line is unknown.
[[nodiscard]] std::string otherEnd(const NetworkDiagramSpec& diagram, const std::string& line, const std::string& bus);

}  // namespace cedplan::html
