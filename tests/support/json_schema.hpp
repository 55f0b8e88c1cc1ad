#pragma once
// Validate a JSON document against one of the project's schemas/ files (valijson).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cedplan::testing {

// Every violation as "<path>: <description>"; empty when the document is valid.
// `schema_file` is a name inside schemas/ (e.g. "design.schema.json"); references to
// sibling schema files are resolved inside schemas/ too.
[[nodiscard]] std::vector<std::string> schemaViolations(const nlohmann::json& document,
                                                        const std::string& schema_file);

// Path of a file in the source tree, e.g. sourcePath("examples/grid_tied3.yaml").
[[nodiscard]] std::string sourcePath(const std::string& relative);

}  // namespace cedplan::testing
