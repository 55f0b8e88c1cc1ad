#pragma once
// Importers of public benchmark data into network file format v1 (docs/import.md).
// Each returns the YAML text (with a comment header recording the source, the conventions
// and every default applied), notes on what was changed, and, on failure, every problem as
// a Diagnostic located in the source file. No exception escapes these functions.
#include "cedplan/model/enum_names.hpp"
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cedplan/io/diagnostic.hpp"
#include "cedplan/io/input_limits.hpp"
#include "cedplan/model/options.hpp"

namespace cedplan {

// Defaults of the importers, stated once (docs/import.md says why).
inline constexpr double kImportDroopGain = 0.3141592653589793;  // R = pi/10 rad/s per p.u., as in examples/
inline constexpr double kImportInverterLoadDamping = 0.001;     // D' at inverter buses, p.u. per rad/s
inline constexpr double kImportNetworkLoadDamping = 0.01;       // D' at network buses (> 0, Def. 3.1.C)
inline constexpr double kImportUnratedPmaxFraction = 0.9;       // pmax = 0.9 C when no rating is given
inline constexpr double kImportPmaxClampFraction = 0.95;        // pmax = 0.95 C when the rating is >= C

// Choices shared by every importer; the comment names the CLI flag each mirrors.
struct ImportOptions {
  bool include_out_of_service = false;  // --include-out-of-service: status-0 branches / open switches too
  double load_range = 1.0;              // --load-range: pl_max = load_range * P_load (>= 0)
  bool slack_as_infinite = false;       // --slack-as-infinite: reference bus / external grid -> infinite
  double droop_gain = kImportDroopGain;                      // --droop-gain: R at every inverter (> 0)
  double inverter_load_damping = kImportInverterLoadDamping;  // --inverter-d-load (>= 0)
  double network_load_damping = kImportNetworkLoadDamping;    // --network-d-load (> 0)
  double unrated_pmax_fraction = kImportUnratedPmaxFraction;  // --unrated-pmax-fraction, in (0, 1)
  double pmax_clamp_fraction = kImportPmaxClampFraction;      // --pmax-clamp-fraction, in (0, 1)
  // --storage-at-loads F (MATPOWER): a load bus without a generator gets a storage inverter with
  // range [-F*Pd, F*Pd] instead of being a passive network bus (0 = off). Designing CED placement
  // for a new microgrid needs inverters where key lines end (Definition 6.6).
  double storage_at_loads = 0.0;
  // The global --max-input-size, --max-buses, --max-lines: the largest source file read, and the
  // largest network written (it must load again). Set by the CLI, not an option of its own.
  InputLimits limits;

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"include_out_of_service", "Also status-0 branches / open switches"}, self.include_out_of_service);
    visit(OptionInfo{"load_range", "pl_max = factor x load", OptionRule::atLeast(0.0)}, self.load_range);
    visit(OptionInfo{"slack_as_infinite", "Reference bus / external grid becomes an infinite bus"},
          self.slack_as_infinite);
    visit(OptionInfo{"droop_gain", "R at every inverter, rad/s per p.u.", OptionRule::positive()}, self.droop_gain);
    visit(OptionInfo{"inverter_d_load", "D' at inverter buses", OptionRule::atLeast(0.0)}, self.inverter_load_damping);
    visit(OptionInfo{"network_d_load", "D' at network buses (> 0)", OptionRule::positive()}, self.network_load_damping);
    visit(OptionInfo{"unrated_pmax_fraction", "pmax / C for unrated branches", OptionRule::openInterval(0.0, 1.0)},
          self.unrated_pmax_fraction);
    visit(OptionInfo{"pmax_clamp_fraction", "pmax / C where the rating is >= C", OptionRule::openInterval(0.0, 1.0)},
          self.pmax_clamp_fraction);
    visit(OptionInfo{"storage_at_loads", "MATPOWER: load buses get a storage inverter of range +-F*Pd (0 = passive)",
                     OptionRule::atLeast(0.0)},
          self.storage_at_loads);
  }
};

struct MatpowerImportOptions {
  ImportOptions common;
  bool voltage_from_case = false;  // --use-case-voltage: V = Vm of the case instead of 1.0

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"use_case_voltage", "MATPOWER: V = Vm of the case instead of 1.0"}, self.voltage_from_case);
  }
};

// Which distributed energy resources of the CIGRE MV network become inverters
// (pandapower's create_cigre_network_mv(with_der=...)); LV has none.
enum class CigreDerVariant { None, PvWind, All };
template <>
struct EnumNames<CigreDerVariant> {
  static constexpr std::array<EnumName<CigreDerVariant>, 3> entries{{{CigreDerVariant::None, "none"}, {CigreDerVariant::PvWind, "pv_wind"}, {CigreDerVariant::All, "all"}}};
};

struct CigreImportOptions {
  ImportOptions common;
  double base_mva = 1.0;                        // --base-mva: S_base of the per-unit system (> 0)
  CigreDerVariant der = CigreDerVariant::All;   // --der none|pv_wind|all

  template <class Self, class Visitor>
  static void forEachOption(Self& self, Visitor&& visit) {
    visit(OptionInfo{"base_mva", "CIGRE: per-unit base power, MVA", OptionRule::positive()}, self.base_mva);
    visit(OptionInfo{"der", "CIGRE MV: which distributed energy resources become inverters"}, self.der);
  }
};

// One thing the importer did that the user should know (a merge, a dropped island, a clamp).
struct ImportNote {
  enum class Level { Info, Warning };
  Level level = Level::Info;
  std::string text;
};

// Counts of the imported network, for reports and tests.
struct ImportSummary {
  std::size_t source_buses = 0;            // buses in the source
  std::size_t source_branches = 0;         // branches (lines + transformers) in the source
  std::size_t buses = 0;                   // buses written
  std::size_t lines = 0;                   // lines written
  std::size_t skipped_out_of_service = 0;  // branches left out (status 0 / open switch)
  std::size_t parallel_groups = 0;         // lines that merge two or more parallel branches
  std::size_t parallel_absorbed = 0;       // branches absorbed into another by those merges
  std::size_t series_eliminated = 0;       // passive buses removed by series combinations
  std::size_t dropped_buses = 0;           // buses outside the kept island (or isolated)
  std::size_t unrated_lines = 0;           // branches with no rating (pmax = fraction of C)
  std::size_t clamped_lines = 0;           // branches whose rating was >= C
  std::size_t inverters = 0;
  std::size_t network_buses = 0;
  std::optional<std::string> infinite_bus;  // id of the infinite bus, if any
};

struct ImportResult {
  std::string yaml;                 // network file text (empty when errors is not)
  std::vector<ImportNote> notes;    // what was merged, dropped, clamped, defaulted
  std::vector<Diagnostic> errors;   // every problem found; empty on success
  ImportSummary summary;
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

// MATPOWER case file (format version 2). `display_name` is the file named in diagnostics
// and in the header; a case's own unit conversions (ohm/kW cases) are replicated.
[[nodiscard]] ImportResult importMatpower(std::string_view case_text, const std::string& display_name,
                                          const MatpowerImportOptions& options);
[[nodiscard]] ImportResult importMatpowerFile(const std::filesystem::path& case_file,
                                              const MatpowerImportOptions& options);

// A folder of CIGRE MV or LV CSV tables as in ../shared/cases/cigre/{mv,lv}
// (buses, lines, transformers, loads, switches, ext_grid; der optional).
[[nodiscard]] ImportResult importCigreDirectory(const std::filesystem::path& directory,
                                                const CigreImportOptions& options);

}  // namespace cedplan
