#pragma once
// Tolerant reading of a run report for the HTML builder: a missing or mistyped field gives the
// default instead of an exception, so a report from an older or newer cedplan still renders.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cedplan::html {

using Json = nlohmann::ordered_json;

// The member `key` of an object, or an empty null value.
[[nodiscard]] const Json& member(const Json& object, const char* key);
[[nodiscard]] std::string text(const Json& object, const char* key, const std::string& fallback = {});
// Numbers, and the report's "inf"/"-inf" strings; anything else is NaN.
[[nodiscard]] double number(const Json& value);
[[nodiscard]] double number(const Json& object, const char* key);
[[nodiscard]] bool flag(const Json& object, const char* key, bool fallback = false);
[[nodiscard]] std::vector<std::string> strings(const Json& array);
// Rows of a series block ([[v, v, …], …]) as column `column` over time.
[[nodiscard]] std::vector<double> column(const Json& rows, std::size_t column);
// Position of `id` in an array of strings, or npos.
[[nodiscard]] std::size_t indexOf(const Json& array, const std::string& id);

}  // namespace cedplan::html
