#pragma once
// Checks on the raw bytes before any YAML parsing: size, emptiness, binary data, UTF-8.
#include <cstddef>
#include <optional>
#include <string_view>

#include "cedplan/model/printable_text.hpp"
#include "io/input_limits.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

using cedplan::utf8SequenceLength;  // model/printable_text.hpp

// The first whole-text problem, if any; texts over `max_bytes` are refused.
[[nodiscard]] std::optional<LocatedProblem> checkText(std::string_view text, std::size_t max_bytes = kMaxInputBytes);

// "file too large (N bytes)" naming the limit and the option that sets it.
[[nodiscard]] LocatedProblem fileTooLarge(std::size_t size, std::size_t max_bytes);

}  // namespace cedplan::io::detail
