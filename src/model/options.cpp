#include "cedplan/model/options.hpp"

#include <charconv>

namespace cedplan {

std::string optionValueText(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  // Whole numbers as integers ("100000", not "1e+05"): counts and sizes read as they were typed.
  const bool whole = std::abs(value) < 1e15 && value == std::floor(value);
  const auto [end, ec] = whole ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 0)
                               : std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(value);
}

std::string OptionRule::describe(const std::string& name) const {
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (!has_lower && !has_upper) return finite ? name + " finite" : name + " any number";
  std::string text;
  if (has_lower) text = optionValueText(lower) + (lower_open ? " < " : " <= ");
  else if (finite) text = "-inf < ";
  text += name;
  if (has_upper) text += (upper_open ? " < " : " <= ") + optionValueText(upper);
  else if (finite) text += " < inf";
  return text;
}

}  // namespace cedplan
