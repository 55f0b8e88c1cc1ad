#include "html_json_access.hpp"

#include <cmath>
#include <limits>

namespace cedplan::html {

const Json& member(const Json& object, const char* key) {
  static const Json kNull;  // immutable: the "absent" value every lookup may return
  if (!object.is_object()) return kNull;
  const auto it = object.find(key);
  return it == object.end() ? kNull : *it;
}

std::string text(const Json& object, const char* key, const std::string& fallback) {
  const Json& v = member(object, key);
  return v.is_string() ? v.get<std::string>() : fallback;
}

double number(const Json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    const std::string s = value.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double number(const Json& object, const char* key) { return number(member(object, key)); }

bool flag(const Json& object, const char* key, bool fallback) {
  const Json& v = member(object, key);
  return v.is_boolean() ? v.get<bool>() : fallback;
}

std::vector<std::string> strings(const Json& array) {
  std::vector<std::string> out;
  if (!array.is_array()) return out;
  for (const Json& v : array)
    if (v.is_string()) out.push_back(v.get<std::string>());
  return out;
}

std::vector<double> column(const Json& rows, std::size_t c) {
  std::vector<double> out;
  if (!rows.is_array()) return out;
  out.reserve(rows.size());
  for (const Json& row : rows)
    out.push_back(row.is_array() && c < row.size() ? number(row[c]) : std::numeric_limits<double>::quiet_NaN());
  return out;
}

std::size_t indexOf(const Json& array, const std::string& id) {
  if (!array.is_array()) return std::string::npos;
  for (std::size_t i = 0; i < array.size(); ++i)
    if (array[i].is_string() && array[i].get<std::string>() == id) return i;
  return std::string::npos;
}

}  // namespace cedplan::html
