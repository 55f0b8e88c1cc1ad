#pragma once
// What the MATPOWER and CIGRE importers share at their public boundary: reading a source
// file, the comment header of the output, and turning every exception into diagnostics.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cedplan/io/importers.hpp"
#include "io/matpower_conversion.hpp"

namespace cedplan::io::detail {

// The whole file; throws InputError (at 0:0) when it is missing, a directory, too large or unreadable.
[[nodiscard]] std::string readSourceFile(const std::filesystem::path& path, std::size_t max_bytes);

// YAML text with the header: `source` lines, then the case's provenance, the conventions and the notes.
[[nodiscard]] ImportResult finishImport(ConvertedNetwork converted, const std::vector<std::string>& source);

// Runs `work` and maps InputError (and anything else thrown) to result.errors; checks the options first.
[[nodiscard]] ImportResult guardedImport(const std::string& display_name, const ImportOptions& options,
                                         const std::function<ImportResult()>& work);

}  // namespace cedplan::io::detail
