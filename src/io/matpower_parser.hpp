#pragma once
// The statements of a MATPOWER case file that matter: the function line, mpc.baseMVA, the
// mpc.bus / mpc.gen / mpc.branch matrices, and the unit conversions some case files make at
// their end (docs/import.md lists the ones recognized). Other fields (gencost, bus_name, ...)
// are skipped. Throws InputError on malformed syntax or an unsupported change of a matrix.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cedplan::io::detail {

struct MatrixCell {
  double value = 0.0;
  int line = 0;
  int column = 0;
};

struct MatlabMatrix {
  bool present = false;
  int line = 0;    // position of the assignment
  int column = 0;
  std::vector<std::vector<MatrixCell>> rows;
};

// A conversion a case file applies to its own matrices after defining them.
struct CaseConversion {
  enum class Kind {
    BranchOhmsToPerUnit,  // r, x divided by (baseKV(bus 1)*1e3)^2 / (baseMVA*1e6)
    LoadsKiloToMega,      // Pd, Qd divided by 1e3
    LoadsTimesFactor,     // Pd multiplied by `factor` (an apparent power at a power factor)
    ReactiveLoadsOnly,    // a change of Qd only (no effect on the lossless model)
  };
  Kind kind = Kind::LoadsKiloToMega;
  double factor = 1.0;
  int line = 0;
  std::string text;  // the statement as written (tokens joined)
};

struct MatpowerFileContent {
  std::string function_name;
  std::string version;
  std::optional<double> base_mva;
  int base_line = 0;
  int base_column = 0;
  MatlabMatrix bus;
  MatlabMatrix gen;
  MatlabMatrix branch;
  std::vector<CaseConversion> conversions;  // in file order
};

[[nodiscard]] MatpowerFileContent parseMatpowerFile(std::string_view text, const std::string& file);

}  // namespace cedplan::io::detail
