#pragma once
// Checks on the raw bytes before any YAML parsing: size, emptiness, binary data, UTF-8.
#include <optional>
#include <string_view>

#include "io/source_position.hpp"

namespace cedplan::io::detail {

// The first whole-text problem, if any.
[[nodiscard]] std::optional<LocatedProblem> checkText(std::string_view text);

}  // namespace cedplan::io::detail
