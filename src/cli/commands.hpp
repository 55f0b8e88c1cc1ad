#pragma once
// One function per subcommand: load, call the library once, emit JSON, return the exit code.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/io/input_limits.hpp"
#include "cedplan/model/network.hpp"

namespace cedplan::cli {

struct CommonOptions {
  std::string network;                // NET.yaml
  std::optional<std::string> output;  // -o FILE (stdout when absent)
  InputLimits limits;                 // --max-input-size, --max-buses, --max-lines
  bool quiet = false;                 // --quiet: no progress line on stderr
};

struct ValidateOptions {
  std::vector<std::string> networks;
  InputLimits limits;
};

struct BoundsOptions {
  CommonOptions common;
  std::string key;  // comma-separated line ids
  std::string method = "faithful";
  bool no_capacity_rows = false;
};

struct SearchCommandOptions {
  CommonOptions common;
  std::string mode = "all";
  std::string method = "faithful";
  std::optional<double> time_limit;
  std::optional<std::uint64_t> search_budget;  // --search-budget: deterministic work budget
  bool force = false;
  bool deployable = false;
  std::size_t threads = 2;
  bool no_capacity_rows = false;
};

struct CutsOptions {
  CommonOptions common;
  std::optional<std::string> scenario;
  std::optional<double> at;
  std::optional<std::string> pref;
  std::optional<std::string> pload;
};

struct DesignCommandOptions {
  CommonOptions common;
  std::optional<std::string> key;
  std::string placement = "auto";
  std::string method = "lp";
  bool no_capacity_rows = false;
  double gamma_margin = 1.1;
  double epsilon = 0.2;
  std::optional<double> time_limit;
  std::optional<std::uint64_t> search_budget;  // --search-budget: deterministic work budget
  bool force = false;
  std::string search_mode = "minimal";  // how the key set is found when --key is not given
  std::size_t threads = 2;
};

struct SimulationCommonOptions {
  double rtol = 1e-8;
  double atol = 1e-10;
  bool series = false;
  std::size_t series_samples = 500;
};

struct SimulateCommandOptions {
  CommonOptions common;
  std::optional<std::string> config;  // CFG.json from `cedplan design -o`
  bool droop_only = false;
  std::string scenario;
  SimulationCommonOptions simulation;
};

struct RunCommandOptions {
  DesignCommandOptions design;
  SimulationCommonOptions simulation;
  std::size_t samples = 50;
  std::uint64_t seed = 1;
  bool no_stress = false;
  bool epsilon_given = false;  // --epsilon fixes epsilon (no rating-aware search)
  std::optional<double> duration;
  std::optional<std::string> html;  // --html REPORT.html (collects the series for it)
  bool json_series = false;         // --series given: the JSON keeps the series too
};

struct ReportCommandOptions {
  std::string input;                  // REPORT.json of `cedplan run`
  std::optional<std::string> output;  // -o REPORT.html (stdout when absent)
};

struct BatchCommandOptions {
  std::vector<std::string> files;
  std::optional<std::string> list;   // a file with one network path per line
  unsigned jobs = 1;                 // -j: networks designed in parallel
  std::optional<std::string> shard;  // "i/n": only inputs i, i+n, i+2n, ... (1-based)
  std::string output;                // OUT.jsonl, appended to and resumable
  DesignCommandOptions design;       // design options for every network (of design.common only limits)
  bool quiet = false;                // --quiet: no progress line on stderr
};

struct ImportCommandOptions {
  std::string format;  // matpower | cigre
  std::string source;  // CASE.m or a CIGRE folder
  std::string output;  // NET.yaml
  bool include_out_of_service = false;
  double load_range = 1.0;
  bool slack_as_infinite = false;
  double droop_gain = 0.3141592653589793;
  double inverter_d_load = 0.001;
  double network_d_load = 0.01;
  double unrated_pmax_fraction = 0.9;
  double pmax_clamp_fraction = 0.95;
  bool use_case_voltage = false;  // matpower
  double storage_at_loads = 0.0;  // matpower
  double base_mva = 1.0;          // cigre
  std::string der = "all";        // cigre
};

struct GenerateCommandOptions {
  std::size_t buses = 30;
  std::size_t extra_lines = 0;
  std::size_t count = 1;
  std::uint64_t seed = 1;
  double network_fraction = 0.1;
  bool infinite_bus = false;
  std::string output_dir;
  std::string prefix = "generated";
};

// Design options from the command line, validated (throws UsageError).
[[nodiscard]] DesignOptions designOptions(const Network& network, const DesignCommandOptions& options);

[[nodiscard]] int runValidate(const ValidateOptions& options);
[[nodiscard]] int runBounds(const BoundsOptions& options);
[[nodiscard]] int runSearch(const SearchCommandOptions& options);
[[nodiscard]] int runCuts(const CutsOptions& options);
[[nodiscard]] int runDesign(const DesignCommandOptions& options);
[[nodiscard]] int runSimulate(const SimulateCommandOptions& options);
[[nodiscard]] int runRun(const RunCommandOptions& options);
[[nodiscard]] int runBatch(const BatchCommandOptions& options);
[[nodiscard]] int runImport(const ImportCommandOptions& options);
[[nodiscard]] int runGenerate(const GenerateCommandOptions& options);
[[nodiscard]] int runReportCommand(const ReportCommandOptions& options);

// report_command.cpp: the HTML of a run report, written atomically; a run report without series.
void writeRunHtml(const nlohmann::ordered_json& run_report, const std::string& path);
void stripSeries(nlohmann::ordered_json& run_report);

}  // namespace cedplan::cli
