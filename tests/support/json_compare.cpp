#include "support/json_compare.hpp"

#include <algorithm>
#include <cmath>

namespace cedplan::testing {

namespace {

void compare(const nlohmann::json& e, const nlohmann::json& a, const std::string& path, double tol,
             std::vector<std::string>& out) {
  const auto report = [&] { out.push_back(path + ": expected " + e.dump() + ", got " + a.dump()); };
  if (e.is_number() && a.is_number()) {
    const double x = e.get<double>();
    const double y = a.get<double>();
    if (std::abs(x - y) > tol * std::max({1.0, std::abs(x), std::abs(y)})) report();
    return;
  }
  if (e.type() != a.type()) return report();
  if (e.is_object()) {
    for (auto it = e.begin(); it != e.end(); ++it) {
      if (!a.contains(it.key())) {
        out.push_back(path + "/" + it.key() + ": missing");
        continue;
      }
      compare(it.value(), a[it.key()], path + "/" + it.key(), tol, out);
    }
    for (auto it = a.begin(); it != a.end(); ++it)
      if (!e.contains(it.key())) out.push_back(path + "/" + it.key() + ": unexpected");
    return;
  }
  if (e.is_array()) {
    if (e.size() != a.size()) return report();
    for (std::size_t i = 0; i < e.size(); ++i) compare(e[i], a[i], path + "/" + std::to_string(i), tol, out);
    return;
  }
  if (e != a) report();
}

}  // namespace

std::vector<std::string> jsonDifferences(const nlohmann::json& expected, const nlohmann::json& actual,
                                         double relative_tolerance) {
  std::vector<std::string> out;
  compare(expected, actual, "", relative_tolerance, out);
  return out;
}

}  // namespace cedplan::testing
