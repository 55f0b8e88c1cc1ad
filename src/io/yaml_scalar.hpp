#pragma once
// Scalar resolution per the YAML 1.2 core schema.
#include <optional>
#include <string>

#include "io/yaml_tree.hpp"

namespace cedplan::io::detail {

// Fills scalar_type and the typed value of `node` from its text and yaml-cpp tag
// ("?" plain, "!" quoted, or an explicit tag). Returns an error text for tags it cannot honour.
[[nodiscard]] std::optional<std::string> resolveScalar(YamlNode& node, const std::string& tag);

}  // namespace cedplan::io::detail
