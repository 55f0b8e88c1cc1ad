#pragma once
// The output file of `cedplan batch` (docs/batch.md): a header line that says what wrote it,
// then one JSON row per network. The header makes the file recognisable, so that batch only
// ever appends to (or repairs) its own files, and records the design options that affect the
// results, so that a rerun with other options does not silently mix rows of both.
//   {"cedplan_batch": 1, "options_digest": "fnv1a64:...", "options": {...}}
// Each row records the content hash of its input ("input_hash"): an input changed since its row
// was written is designed again.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/io/input_limits.hpp"

namespace cedplan::cli {

inline constexpr int kBatchFormatVersion = 1;

// 64-bit FNV-1a of the bytes as "fnv1a64:<16 hex digits>": it detects changed content, it is
// not meant to resist someone forging a collision.
[[nodiscard]] std::string contentHash(const std::string& bytes);

// contentHash of the file's first limits.max_bytes + 1 bytes ("" when it cannot be opened):
// enough to tell a changed input, never an unbounded read.
[[nodiscard]] std::string fileContentHash(const std::string& path, const InputLimits& limits);

// The header line (with its newline) for these options: every design option except the number
// of threads (results do not depend on it), and the input limits.
// `allow_outside_range` enters the options only when set, so that the digest of a run without
// --allow-outside-range is the one written before the flag existed.
[[nodiscard]] std::string batchHeaderLine(const DesignOptions& design, const InputLimits& limits,
                                          bool allow_outside_range);

// What an existing OUT holds. Throws UsageError when OUT exists, is not empty and does not
// start with a batch header line (nothing is changed then).
struct BatchOutputFile {
  bool exists = false;              // false: no file or an empty one
  nlohmann::ordered_json header;    // the parsed header line
  std::string header_line;          // as written, with its newline
  std::vector<std::string> rows;    // complete row lines, with their newlines
  bool partial_last_line = false;   // a killed run left half a row
};
[[nodiscard]] BatchOutputFile readBatchOutput(const std::string& path);

}  // namespace cedplan::cli
