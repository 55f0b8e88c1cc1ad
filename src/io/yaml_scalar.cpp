#include "io/yaml_scalar.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

namespace cedplan::io::detail {

namespace {

constexpr std::string_view kCoreTagPrefix = "tag:yaml.org,2002:";

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isOctalDigit(char c) { return c >= '0' && c <= '7'; }
bool isHexDigit(char c) { return isDigit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }

template <class Predicate>
bool allOf(std::string_view s, Predicate p) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!p(c)) return false;
  return true;
}

bool isNull(std::string_view s) { return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL"; }

std::optional<bool> asBool(std::string_view s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

// [-+]?[0-9]+ | 0o[0-7]+ | 0x[0-9a-fA-F]+; `out_of_range` when it does not fit int64.
std::optional<std::int64_t> asInt(std::string_view s, bool& out_of_range) {
  out_of_range = false;
  int base = 10;
  std::string_view digits = s;
  bool negative = false;
  if (s.starts_with("0o") && allOf(s.substr(2), isOctalDigit)) {
    base = 8;
    digits = s.substr(2);
  } else if (s.starts_with("0x") && allOf(s.substr(2), isHexDigit)) {
    base = 16;
    digits = s.substr(2);
  } else {
    if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) {
      negative = digits.front() == '-';
      digits.remove_prefix(1);
    }
    if (!allOf(digits, isDigit)) return std::nullopt;
  }
  std::uint64_t magnitude = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude, base);
  const std::uint64_t limit =
      negative ? std::uint64_t{1} << 63 : static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (ec == std::errc::result_out_of_range || end != digits.data() + digits.size() || magnitude > limit) {
    out_of_range = true;
    return std::nullopt;
  }
  if (negative) return magnitude == limit ? std::numeric_limits<std::int64_t>::min()
                                          : -static_cast<std::int64_t>(magnitude);
  return static_cast<std::int64_t>(magnitude);
}

// [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)? | [-+]?\.inf | \.nan (and case variants)
std::optional<double> asFloat(std::string_view s) {
  std::string_view body = s;
  bool negative = false;
  if (!body.empty() && (body.front() == '-' || body.front() == '+')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body == ".inf" || body == ".Inf" || body == ".INF")
    return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::numeric_limits<double>::quiet_NaN();

  std::size_t i = 0;
  std::size_t mantissa_digits = 0;
  while (i < body.size() && isDigit(body[i])) ++i, ++mantissa_digits;
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (i < body.size() && isDigit(body[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return std::nullopt;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    if (i < body.size() && (body[i] == '-' || body[i] == '+')) ++i;
    const std::size_t exponent_start = i;
    while (i < body.size() && isDigit(body[i])) ++i;
    if (i == exponent_start) return std::nullopt;
  }
  if (i != body.size()) return std::nullopt;
  // Correctly rounded, like strtod in the "C" locale (which it falls back to for what
  // from_chars refuses: a leading '+', overflow to +-inf, which the converter reports as "not a
  // finite number", and underflow).
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::general);
  if (ec == std::errc() && end == s.data() + s.size()) return value;
  const std::string copy(s);
  return std::strtod(copy.c_str(), nullptr);
}

void setString(YamlNode& node) { node.scalar_type = ScalarType::String; }

// "!!float" rather than "tag:yaml.org,2002:float" in messages.
std::string shortTag(const std::string& tag) {
  return std::string_view(tag).starts_with(kCoreTagPrefix) ? "!!" + tag.substr(kCoreTagPrefix.size()) : tag;
}

}  // namespace

std::optional<std::string> resolveScalar(YamlNode& node, const std::string& tag) {
  const std::string_view text = node.text;
  const std::string_view tag_view = tag;
  if (tag_view == "!" || (tag_view.starts_with(kCoreTagPrefix) && tag_view.substr(kCoreTagPrefix.size()) == "str")) {
    setString(node);
    return std::nullopt;
  }
  const bool plain = tag == "?" || tag.empty();
  const std::string_view core = std::string_view(tag).starts_with(kCoreTagPrefix)
                                    ? std::string_view(tag).substr(kCoreTagPrefix.size())
                                    : std::string_view();
  if (!plain && core.empty()) return "unsupported tag '" + shortTag(tag) + "'";

  if ((plain || core == "null") && isNull(text)) {
    node.scalar_type = ScalarType::Null;
    return std::nullopt;
  }
  if (plain || core == "bool") {
    if (const auto b = asBool(text)) {
      node.scalar_type = ScalarType::Bool;
      node.bool_value = *b;
      return std::nullopt;
    }
  }
  if (plain || core == "int") {
    bool out_of_range = false;
    if (const auto i = asInt(text, out_of_range)) {
      node.scalar_type = ScalarType::Int;
      node.int_value = *i;
      return std::nullopt;
    }
    if (out_of_range) {  // too large for a 64-bit integer: keep it as a (finite) number
      node.scalar_type = ScalarType::Float;
      node.float_value = std::strtod(std::string(text).c_str(), nullptr);
      return std::nullopt;
    }
  }
  if (plain || core == "float") {
    if (const auto f = asFloat(text)) {
      node.scalar_type = ScalarType::Float;
      node.float_value = *f;
      return std::nullopt;
    }
  }
  if (plain) {
    setString(node);
    return std::nullopt;
  }
  return "value '" + std::string(text) + "' does not match its tag '" + shortTag(tag) + "'";
}

}  // namespace cedplan::io::detail
