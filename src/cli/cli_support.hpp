#pragma once
// CLI-side helpers: parsing option values that name network elements, writing outputs.
// Everything here is at the I/O boundary: problems are thrown as UsageError (exit 2).
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cedplan/model/key_line_set.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan::cli {

enum ExitCode : int { kDone = 0, kNoValidConfiguration = 1, kBadInput = 2, kInternalError = 3 };

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "3-4,1-3" -> key set; every id must be a line of the network ("" -> empty set).
[[nodiscard]] KeyLineSet parseKeySet(const Network& network, const std::string& text);

// "1=0.5,3=1.25" -> values for the named buses (into `values`, indexed by bus).
void parseBusValues(const Network& network, const std::string& option, const std::string& text,
                    std::vector<double>& values);

// "1048576", "64K", "64MiB", "1G" (binary units) -> bytes, for --max-input-size.
[[nodiscard]] std::size_t parseByteSize(const std::string& option, const std::string& text);

// Print to stdout, or write atomically to `output` when it is set.
void emit(const nlohmann::ordered_json& document, const std::optional<std::string>& output);

// Writes `text` to standard output and flushes it; a failed write (a full disk, a closed pipe)
// throws UsageError "cannot write to standard output: <reason>" (docs/reliability.md).
void writeStdout(const std::string& text);

// Throws UsageError when anything is still unwritten on standard output or a write to it failed
// (help and version texts, lines printed before): called once, before cedplan exits.
void finishStdout();

// Refuses an output path that names the same file as one of the inputs (or as another output),
// before anything is computed: `bounds x.yaml -o x.yaml` would replace the network.
void refuseSameFile(const std::string& output_option, const std::string& output,
                    const std::string& other_option, const std::string& other);

}  // namespace cedplan::cli
