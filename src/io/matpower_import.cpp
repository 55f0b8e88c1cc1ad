// Public entry points of the MATPOWER importer (include/cedplan/io/importers.hpp).
#include <filesystem>

#include "cedplan/io/importers.hpp"
#include "io/matpower_import_support.hpp"
#include "io/matpower_number_text.hpp"
#include "io/matpower_parser.hpp"
#include "io/matpower_reader.hpp"

namespace cedplan {

namespace {

ImportResult importText(std::string_view text, const std::string& display_name, const MatpowerImportOptions& options) {
  using namespace io::detail;
  const MatpowerFileContent content = parseMatpowerFile(text, display_name);
  PowerCase power_case = readMatpowerCase(content, display_name, options.voltage_from_case);
  const std::string stem = std::filesystem::path(display_name).stem().string();
  const std::string function = content.function_name.empty() ? stem : content.function_name;
  power_case.name = function + " (MATPOWER case)";
  std::vector<std::string> source{
      "Imported by cedplan import matpower from " + display_name,
      "Source: MATPOWER case '" + function + "'" +
          (content.version.empty() ? std::string() : ", case format version " + content.version) +
          ", baseMVA = " + numberText(power_case.base_mva) + "; " + std::to_string(power_case.buses.size()) +
          " buses, " + std::to_string(power_case.branches.size()) + " branches, " +
          std::to_string(power_case.generators.size()) + " generators in the source"};
  for (const std::string& p : power_case.provenance) source.push_back("Unit conversion: " + p);
  ImportResult result = finishImport(convertPowerCase(power_case, options.common, options.voltage_from_case), source);
  return result;
}

}  // namespace

ImportResult importMatpower(std::string_view case_text, const std::string& display_name,
                            const MatpowerImportOptions& options) {
  return io::detail::guardedImport(display_name, options.common,
                                   [&] { return importText(case_text, display_name, options); });
}

ImportResult importMatpowerFile(const std::filesystem::path& case_file, const MatpowerImportOptions& options) {
  const std::string display_name = case_file.string();
  return io::detail::guardedImport(display_name, options.common, [&] {
    const std::string text = io::detail::readSourceFile(case_file, options.common.limits.max_bytes);
    return importText(text, display_name, options);
  });
}

}  // namespace cedplan
