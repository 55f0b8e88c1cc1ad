#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cedplan/io/diagnostic.hpp"
#include "cedplan/io/input_limits.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// Result of reading a network file: the network, or every problem found; and the warnings
// (problems the loader was told to accept), with either.
struct LoadResult {
  std::variant<Network, std::vector<Diagnostic>> value;
  std::vector<Diagnostic> warnings;  // Diagnostic::Severity::Warning, in file order
  [[nodiscard]] bool ok() const { return value.index() == 0; }
};

// Scenario inputs outside the expected operating range (checkScenarioRanges, SPEC §3): errors,
// or (--allow-outside-range) warnings, the network then loaded with those scenarios as they are.
enum class OutsideRange { Refuse, Allow };

// Parse YAML format version 1 (SPEC §10), enforce schemas/network.schema.json, then the
// semantic checks of checkNetwork() and checkScenarioRanges(). `display_name` is used as the
// file in diagnostics. A file beyond `limits` is one diagnostic naming the limit; at most 100
// diagnostics (and 100 warnings) are returned (a last one counts the rest).
[[nodiscard]] LoadResult parseNetwork(std::string_view yaml_text, const std::string& display_name,
                                      const InputLimits& limits = {},
                                      OutsideRange outside_range = OutsideRange::Refuse);

// Read and parse a file; an unreadable file is a diagnostic too. A regular file over the limit
// is refused from its size; from a pipe or device at most limits.max_bytes + 64 KiB are read.
[[nodiscard]] LoadResult readNetworkFile(const std::filesystem::path& path, const InputLimits& limits = {},
                                         OutsideRange outside_range = OutsideRange::Refuse);

// Convenience for callers that want an exception: throws InputError. Refuses scenarios outside
// the range (a caller that allows them must show the warnings: readNetworkFile).
[[nodiscard]] Network loadNetwork(const std::filesystem::path& path, const InputLimits& limits = {});

}  // namespace cedplan
