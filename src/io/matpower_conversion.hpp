#pragma once
// PowerCase -> Network under the import conventions of docs/import.md (shared by the MATPOWER
// and CIGRE importers): branch selection, tap folding, series and parallel reduction, pmax
// from ratings, islands, bus kinds and ranges. Throws InputError with every problem found.
#include <string>
#include <vector>

#include "cedplan/io/importers.hpp"
#include "cedplan/model/network.hpp"
#include "io/matpower_case.hpp"

namespace cedplan::io::detail {

struct ConvertedNetwork {
  Network network;
  std::vector<std::string> bus_comments;   // per bus of `network`, may be empty
  std::vector<std::string> line_comments;  // per line of `network`, may be empty
  std::vector<std::string> conventions;    // for the file header, with the values applied
  std::vector<ImportNote> notes;
  ImportSummary summary;
};

[[nodiscard]] ConvertedNetwork convertPowerCase(const PowerCase& power_case, const ImportOptions& options,
                                                bool voltage_from_case);

// Problems with the option values (names are the CLI flags); empty when all are usable.
[[nodiscard]] std::vector<Diagnostic> checkImportOptions(const ImportOptions& options);

}  // namespace cedplan::io::detail
