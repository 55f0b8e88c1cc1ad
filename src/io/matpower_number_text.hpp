#pragma once
// Shortest decimal text that reads back as the same double ("inf", "-inf", "nan" otherwise),
// for messages and comments of the importers.
#include <string>

namespace cedplan::io::detail {

[[nodiscard]] std::string numberText(double value);

}  // namespace cedplan::io::detail
