#pragma once
// The CIGRE MV/LV CSV tables of ../shared/cases/cigre (transcribed from pandapower) as a
// PowerCase on S_base = options.base_mva: lines and transformers as branches, closed bus
// couplers merged, open switches as out-of-service branches, loads, DER of the chosen variant,
// and the external grid as the reference bus. Throws InputError with every problem found.
#include <filesystem>

#include "cedplan/io/importers.hpp"
#include "io/matpower_case.hpp"

namespace cedplan::io::detail {

[[nodiscard]] PowerCase readCigreCase(const std::filesystem::path& directory, const CigreImportOptions& options);

}  // namespace cedplan::io::detail
