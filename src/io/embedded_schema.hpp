#pragma once
// schemas/network.schema.json and schemas/configuration.schema.json, compiled into the library (see src/CMakeLists.txt) so that the
// binary validates input from any working directory.
#include <string_view>

namespace cedplan::io::detail {

[[nodiscard]] std::string_view networkSchemaText();
// schemas/configuration.schema.json, the configuration file of `simulate/run --config`.
[[nodiscard]] std::string_view configurationSchemaText();

}  // namespace cedplan::io::detail
