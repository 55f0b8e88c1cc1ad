#pragma once
// The report's style sheet, inlined in <head> (no external file, font or URL).
#include <string_view>

namespace cedplan::html {

[[nodiscard]] std::string_view styleSheet();

}  // namespace cedplan::html
