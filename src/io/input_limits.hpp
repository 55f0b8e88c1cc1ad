#pragma once
// Resource limits of the input layer: a hostile or broken file must fail fast and clearly.
// The configurable ones are cedplan::InputLimits (public); these are derived or fixed.
#include <cstddef>

#include "cedplan/io/input_limits.hpp"

namespace cedplan::io::detail {

// Largest input of the readers without a configurable limit (configuration JSON, importers).
inline constexpr std::size_t kMaxInputBytes = InputLimits{}.max_bytes;

// Nesting of sequences and mappings; the format itself needs 6 levels.
inline constexpr std::size_t kMaxNestingDepth = 64;

// YAML nodes (aliases expanded) beyond those of buses and lines: name, scenarios, steps.
inline constexpr std::size_t kBaseDocumentNodes = 1'000'000;
// Nodes of the largest bus (8 keys, 8 values, the mapping) and line (6 keys) the format allows.
inline constexpr std::size_t kNodesPerBus = 17;
inline constexpr std::size_t kNodesPerLine = 13;

// Node budget of a document: bounds "billion laughs" alias bombs and flat junk alike, while
// every file within the bus and line limits fits.
[[nodiscard]] constexpr std::size_t maxDocumentNodes(const InputLimits& limits) {
  return kBaseDocumentNodes + kNodesPerBus * limits.max_buses + kNodesPerLine * limits.max_lines;
}

// Diagnostics reported per file; the rest are counted in one last diagnostic.
inline constexpr std::size_t kMaxDiagnostics = 100;

}  // namespace cedplan::io::detail
