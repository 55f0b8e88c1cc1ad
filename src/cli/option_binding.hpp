#pragma once
// Binds a library options struct to a CLI11 command: one flag per OptionInfo of its
// forEachOption list (include/cedplan/model/options.hpp), straight onto the struct's members,
// so that the defaults shown by --help are the struct's own. Flag names: --gamma-margin for
// gamma_margin; a bool that defaults to true is the flag --no-NAME. Enums take their names
// (model/enum_names.hpp), through a CLI11 transformer. Values are checked after parsing by
// throwOnProblems(optionProblems(options)), in the library's words.
#include <CLI/CLI.hpp>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/options.hpp"

namespace cedplan::cli {

// "gamma_margin" -> "--gamma-margin" ("--no-capacity-rows" when negated).
[[nodiscard]] std::string flagOf(const std::string& option, bool negated = false);

// Throws UsageError naming the flag, the value and the rule of the first problem.
void throwOnProblems(const std::vector<OptionProblem>& problems);

template <NamedEnum E>
[[nodiscard]] CLI::Validator enumTransformer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<E> value = parseEnum<E>(text);
        if (!value) return "'" + text + "' is not one of " + enumChoices<E>();
        text = std::to_string(static_cast<std::underlying_type_t<E>>(*value));
        return {};
      },
      enumChoices<E>("|"));
}

class OptionBinder {
 public:
  // `skip`: option names not bound here (a command that binds them otherwise, e.g. --key).
  explicit OptionBinder(CLI::App& command, std::set<std::string> skip = {})
      : command_(&command), skip_(std::move(skip)) {}

  template <typename T>
  void operator()(const OptionInfo& info, T& value) const {
    if (!info.on_command_line || skip_.count(info.name) > 0) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (value) {
        command_->add_flag_callback(flagOf(info.name, true), [&value] { value = false; }, info.description);
      } else {
        command_->add_flag(flagOf(info.name), value, info.description);
      }
    } else if constexpr (NamedEnum<T>) {
      command_->add_option(flagOf(info.name), value, info.description)
          ->transform(enumTransformer<T>())
          ->default_str(toString(value));
    } else if constexpr (option_detail::IsOptional<T>::value) {
      command_->add_option(flagOf(info.name), value, info.description);
    } else {
      command_->add_option(flagOf(info.name), value, info.description)->capture_default_str();
    }
  }

 private:
  CLI::App* command_;
  std::set<std::string> skip_;
};

template <typename Options>
void bindOptions(CLI::App& command, Options& options, std::set<std::string> skip = {}) {
  Options::forEachOption(options, OptionBinder(command, std::move(skip)));
}

}  // namespace cedplan::cli
