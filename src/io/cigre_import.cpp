// Public entry point of the CIGRE importer (include/cedplan/io/importers.hpp).
#include <cmath>

#include "cedplan/io/importers.hpp"
#include "io/cigre_case.hpp"
#include "io/matpower_import_support.hpp"
#include "io/matpower_number_text.hpp"

namespace cedplan {

ImportResult importCigreDirectory(const std::filesystem::path& directory, const CigreImportOptions& options) {
  const std::string display_name = directory.string();
  return io::detail::guardedImport(display_name, options.common, [&] {
    using namespace io::detail;
    if (!(std::isfinite(options.base_mva) && options.base_mva > 0.0)) {
      throw InputError({Diagnostic{"command line", 0, 0, "--base-mva = " + numberText(options.base_mva), "--base-mva",
                                   "an MVA base > 0"}});
    }
    if (!std::filesystem::is_directory(directory)) {
      throw InputError({Diagnostic{display_name, 0, 0, "not a directory", "",
                                   "a folder with buses.csv, lines.csv, transformers.csv, loads.csv, switches.csv, "
                                   "ext_grid.csv (der.csv optional)"}});
    }
    PowerCase power_case = readCigreCase(directory, options);
    const std::string label = directory.filename().empty() ? directory.parent_path().filename().string()
                                                           : directory.filename().string();
    power_case.name = "CIGRE " + label + " benchmark (pandapower create_cigre_network_" + label + " tables)";
    std::vector<std::string> source{
        "Imported by cedplan import cigre from " + display_name,
        "Source: CIGRE TB 575 benchmark as transcribed from pandapower (see the folder's README); " +
            std::to_string(power_case.buses.size()) + " buses after coupler merges, " +
            std::to_string(power_case.branches.size()) + " branches (lines + transformers); S_base = " +
            numberText(options.base_mva) + " MVA (--base-mva); V = 1.0 p.u. (ext_grid vm_pu ignored); "
            "transformer phase shifts ignored (all equal; a loop through two transformers passes them in opposite directions)"};
    for (const std::string& p : power_case.provenance) source.push_back("Source data: " + p);
    return finishImport(convertPowerCase(power_case, options.common, false), source);
  });
}

}  // namespace cedplan
