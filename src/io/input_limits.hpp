#pragma once
// Resource limits of the input layer: a hostile or broken file must fail fast and clearly.
#include <cstddef>

namespace cedplan::io::detail {

// Largest input accepted; network files are kilobytes, 64 MiB leaves room for generated ones.
inline constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

// Nodes after alias expansion; bounds "billion laughs" documents (an honest file of 100k
// buses stays below it).
inline constexpr std::size_t kMaxExpandedNodes = 1'000'000;

// Nesting of sequences and mappings; the format itself needs 6 levels.
inline constexpr std::size_t kMaxNestingDepth = 64;

}  // namespace cedplan::io::detail
