#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cedplan/io/diagnostic.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan {

// Result of reading a network file: the network, or every problem found.
struct LoadResult {
  std::variant<Network, std::vector<Diagnostic>> value;
  [[nodiscard]] bool ok() const { return value.index() == 0; }
};

// Parse YAML format version 1 (SPEC §10), enforce schemas/network.schema.json, then the
// semantic checks of checkNetwork(). `display_name` is used as the file in diagnostics.
[[nodiscard]] LoadResult parseNetwork(std::string_view yaml_text, const std::string& display_name);

// Read and parse a file; an unreadable file is a diagnostic too.
[[nodiscard]] LoadResult readNetworkFile(const std::filesystem::path& path);

// Convenience for callers that want an exception: throws InputError.
[[nodiscard]] Network loadNetwork(const std::filesystem::path& path);

}  // namespace cedplan
