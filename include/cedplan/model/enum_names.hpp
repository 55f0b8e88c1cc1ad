#pragma once
// Names of enum values, held once per enum and used in both directions: printed by the JSON
// writer, the HTML report and the CLI summary, parsed by the CLI (CLI11 transformers), the
// network and configuration loaders. Each named enum specialises EnumNames next to its own
// declaration:
//   template <> struct EnumNames<BoundMethod> {
//     static constexpr std::array<EnumName<BoundMethod>, 3> entries{{{BoundMethod::Faithful, "faithful"}, ...}};
//   };
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace cedplan {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

template <typename E>
struct EnumNames;  // specialised per enum (see above)

template <typename E>
concept NamedEnum = std::is_enum_v<E> && requires { EnumNames<E>::entries; };

// The value's name; every enumerator has one (tests/model/test_enum_names.cpp checks the tables).
template <NamedEnum E>
[[nodiscard]] constexpr const char* toString(E value) {
  for (const EnumName<E>& entry : EnumNames<E>::entries)
    if (entry.value == value) return entry.name;
  return "?";
}

// The value named `text` (exact match), or nothing.
template <NamedEnum E>
[[nodiscard]] constexpr std::optional<E> parseEnum(std::string_view text) {
  for (const EnumName<E>& entry : EnumNames<E>::entries)
    if (text == entry.name) return entry.value;
  return std::nullopt;
}

// "faithful, tightened, lp": the accepted names, for messages and help texts.
template <NamedEnum E>
[[nodiscard]] std::string enumChoices(std::string_view separator = ", ") {
  std::string out;
  for (const EnumName<E>& entry : EnumNames<E>::entries) {
    if (!out.empty()) out += separator;
    out += entry.name;
  }
  return out;
}

}  // namespace cedplan
