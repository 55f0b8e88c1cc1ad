#pragma once
// Options of the library, each declared once: its member (with the default as initializer),
// its name, a description and the rule its value must satisfy. An options struct lists them in
// a static forEachOption(self, visitor), HiGHS OptionRecord style; the same list drives
// validation here and the command line binding in src/cli/option_binding.hpp (the flag of
// option `gamma_margin` is --gamma-margin; a bool that defaults to true is the flag --no-NAME).
//   template <class Self, class Visitor>
//   static void forEachOption(Self& self, Visitor&& visit) {
//     visit(OptionInfo{"gamma_margin", "gamma_max = eq. (157) bound x margin", OptionRule::atLeast(1.0)}, self.gamma_margin);
//   }
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace cedplan {

// The values an option accepts: a finite number in [lower, upper] (either end open or
// infinite). Integers and optional values are checked the same way (an unset optional passes).
struct OptionRule {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool lower_open = false;
  bool upper_open = false;
  bool finite = true;  // NaN and +-inf are refused

  [[nodiscard]] static constexpr OptionRule any() { return {}; }
  [[nodiscard]] static constexpr OptionRule atLeast(double x) { return {x}; }
  [[nodiscard]] static constexpr OptionRule positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  [[nodiscard]] static constexpr OptionRule openInterval(double a, double b) { return {a, b, true, true}; }
  [[nodiscard]] static constexpr OptionRule closedInterval(double a, double b) { return {a, b}; }
  [[nodiscard]] static constexpr OptionRule halfOpen(double a, double b) { return {a, b, false, true}; }

  [[nodiscard]] bool accepts(double x) const {
    if (std::isnan(x)) return false;
    if (finite && !std::isfinite(x)) return false;
    const bool above = lower_open ? x > lower : x >= lower;
    const bool below = upper_open ? x < upper : x <= upper;
    return above && below;
  }
  // "0 < epsilon < 1", "gamma_margin >= 1", "a finite number" for `name`.
  [[nodiscard]] std::string describe(const std::string& name) const;
};

struct OptionInfo {
  const char* name;         // snake_case; the CLI flag is --name with '-' for '_'
  const char* description;  // one line, units included
  OptionRule rule = OptionRule::any();
  bool on_command_line = true;  // false: set by programs only (tests, benchmarks)
};

// One option whose value breaks its rule: "gamma_margin = 0.5: must satisfy gamma_margin >= 1".
struct OptionProblem {
  std::string option;  // OptionInfo::name
  std::string value;   // as given, shortest round-trip text
  std::string rule;    // OptionRule::describe(option)
  [[nodiscard]] std::string message() const { return option + " = " + value + ": must satisfy " + rule; }
};

[[nodiscard]] std::string optionValueText(double value);

namespace option_detail {

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

struct RuleChecker {
  std::vector<OptionProblem>* problems;
  template <typename T>
  void operator()(const OptionInfo& info, const T& value) const {
    if constexpr (IsOptional<T>::value) {
      if (value) (*this)(info, *value);
    } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double x = static_cast<double>(value);
      if (!info.rule.accepts(x)) problems->push_back({info.name, optionValueText(x), info.rule.describe(info.name)});
    }
    // bools and enums: every value of the type is valid
  }
};

}  // namespace option_detail

// Every option of `options` (Options::forEachOption) that breaks its rule, in declaration order.
template <typename Options>
[[nodiscard]] std::vector<OptionProblem> optionProblems(const Options& options) {
  std::vector<OptionProblem> problems;
  Options::forEachOption(options, option_detail::RuleChecker{&problems});
  return problems;
}

}  // namespace cedplan
