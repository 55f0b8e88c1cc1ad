#pragma once
// A `cedplan run` report read back by `cedplan report` is checked before it is rendered: the
// verdict it states must follow from the scenario results it holds (a hand-edited "valid" next
// to "8 of 9 held" is refused, not shown).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace cedplan {

// Why the report's verdict does not match its own scenario results; nullopt when it does.
// Re-derived as the main job does: a scenario holds under CED when its CED simulation has
// status ok, is synchronized and exceeds no pmax; "valid" needs a valid design, every scenario
// held and no verification problem.
[[nodiscard]] std::optional<std::string> runReportInconsistency(const nlohmann::ordered_json& report);

}  // namespace cedplan
