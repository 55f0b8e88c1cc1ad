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

// Result of reading a network file: the network, or every problem found.
struct LoadResult {
  std::variant<Network, std::vector<Diagnostic>> value;
  [[nodiscard]] bool ok() const { return value.index() == 0; }
};

// Parse YAML format version 1 (SPEC §10), enforce schemas/network.schema.json, then the
// semantic checks of checkNetwork(). `display_name` is used as the file in diagnostics.
// A file beyond `limits` is one diagnostic naming the limit; at most 100 diagnostics are
// returned (a last one counts the rest).
[[nodiscard]] LoadResult parseNetwork(std::string_view yaml_text, const std::string& display_name,
                                      const InputLimits& limits = {});

// Read and parse a file; an unreadable file is a diagnostic too. A regular file over the limit
// is refused from its size; from a pipe or device at most limits.max_bytes + 64 KiB are read.
[[nodiscard]] LoadResult readNetworkFile(const std::filesystem::path& path, const InputLimits& limits = {});

// Convenience for callers that want an exception: throws InputError.
[[nodiscard]] Network loadNetwork(const std::filesystem::path& path, const InputLimits& limits = {});

}  // namespace cedplan
