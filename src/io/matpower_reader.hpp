#pragma once
// From the parsed MATPOWER matrices to a PowerCase: column layout of case format version 2,
// value checks (every problem collected), and the case file's own unit conversions.
// Throws InputError with every problem found.
#include <string>

#include "io/matpower_case.hpp"
#include "io/matpower_parser.hpp"

namespace cedplan::io::detail {

[[nodiscard]] PowerCase readMatpowerCase(const MatpowerFileContent& content, const std::string& file,
                                         bool need_voltages);

}  // namespace cedplan::io::detail
