#pragma once
// schemas/network.schema.json, compiled into the library (see src/CMakeLists.txt) so that the
// binary validates input from any working directory.
#include <string_view>

namespace cedplan::io::detail {

[[nodiscard]] std::string_view networkSchemaText();

}  // namespace cedplan::io::detail
