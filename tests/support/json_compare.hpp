#pragma once
// Compare JSON documents: numbers within a relative tolerance, everything else exactly.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cedplan::testing {

// Every difference as "<json pointer>: expected X, got Y"; empty when equal.
[[nodiscard]] std::vector<std::string> jsonDifferences(const nlohmann::json& expected,
                                                       const nlohmann::json& actual,
                                                       double relative_tolerance);

}  // namespace cedplan::testing
