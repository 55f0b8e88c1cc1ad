#pragma once
// One function per subcommand: load, call the library once, emit JSON, return the exit code.
// The library's options structs are bound to the command line as they are (option_binding.hpp);
// what is here is only what the command line itself adds (files, ids to parse, outputs).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/io/diagnostic.hpp"
#include "cedplan/io/importers.hpp"
#include "cedplan/io/input_limits.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/network_generator.hpp"
#include "cedplan/report/run_detail.hpp"
#include "cedplan/simulation/main_job.hpp"

namespace cedplan::cli {

// Valid before or after the subcommand's name.
struct GlobalOptions {
  InputLimits limits;  // --max-input-size, --max-buses, --max-lines
  bool quiet = false;  // --quiet: no progress line on stderr
  // --allow-outside-range: scenario inputs outside the declared range are warnings, not errors
  // (the scenarios run, marked outside_range; docs/file-format.md)
  bool allow_outside_range = false;
};

struct NetworkOutput {
  std::string network;                // NET.yaml
  std::optional<std::string> output;  // -o FILE (stdout when absent)
};

struct ValidateCommand {
  std::vector<std::string> networks;
};

// bounds and search use the bound method of design, run and batch by default (issue 12): kvl,
// the angle law kept (docs/lp-method.md); --method faithful reproduces the dissertation's tables.
struct BoundsCommand {
  NetworkOutput io;
  std::string key;  // comma-separated line ids
  BoundOptions bounds = DesignOptions{}.bounds();
};

struct SearchCommand {
  NetworkOutput io;
  SearchOptions search = [] {
    SearchOptions options;
    options.bounds = DesignOptions{}.bounds();
    return options;
  }();
};

struct CutsCommand {
  NetworkOutput io;
  std::optional<std::string> scenario;
  std::optional<double> at;
  std::optional<std::string> pref;
  std::optional<std::string> pload;
};

struct DesignCommand {
  NetworkOutput io;
  std::optional<std::string> key;  // --key: comma-separated line ids
  DesignOptions design;
  bool fixed_epsilon = false;      // --epsilon was given: the ramp width is not searched
};

struct SimulateCommand {
  NetworkOutput io;
  std::optional<std::string> config;  // CFG.json: a configuration file or `cedplan design -o`
  bool droop_only = false;
  std::string scenario;
  SimulationOptions simulation;
};

struct RunCommand {
  NetworkOutput io;
  std::optional<std::string> key;
  MainJobOptions job;
  std::optional<std::string> config;  // --config CFG.json: verify it instead of designing
  std::optional<std::string> html;  // --html REPORT.html (collects the series for it)
  std::optional<std::string> csv;   // --csv LOADING.csv: the line loading table
  std::optional<std::size_t> jobs;  // -j: scenarios verified in parallel (default: the number of cores)
  ReportDetail detail = ReportDetail::Summary;  // --detail: which scenarios the JSON keeps in full
};

struct AuditCommand {
  NetworkOutput io;
  AuditOptions audit;
  bool no_witness = false;          // --no-witness: no equilibria at the corners
  std::optional<std::string> html;  // --html AUDIT.html
  std::optional<std::string> csv;   // --csv LINES.csv
};

struct ReportCommand {
  std::string input;                  // REPORT.json of `cedplan run`
  std::optional<std::string> output;  // -o REPORT.html (stdout when absent)
};

// Work budget of each network's key line search in a batch, unless --search-budget or
// --time-limit is given: what a stopped search of a generated 30-bus network (3 chords) did in
// the former 0.1 s default (4000-9000 on the loaded 2-core dev machine, median 8800), and the
// same lines on any machine (docs/batch.md).
inline constexpr std::uint64_t kBatchSearchBudget = 10000;

// What became of one network of the batch (the `status` of its JSON line).
// A row's outcome. A valid design is `ok` only when its worst-case duties stay within every rating
// (what `run` would then decide from the bound); otherwise it says which rating fails.
enum class BatchStatus { Ok, NeedsLargerCedRating, DroopOutOfRange, NoValidConfiguration, InvalidInput, InternalError };

struct BatchCommand {
  std::vector<std::string> files;
  std::optional<std::string> list;   // a file with one network path per line
  unsigned jobs = 1;                 // -j: networks designed in parallel
  std::optional<std::string> shard;  // "i/n": only inputs i, i+n, i+2n, ... (1-based)
  std::string output;                // OUT.jsonl, appended to and resumable
  bool force_resume = false;         // append to OUT even if it was written with other options
  DesignOptions design;              // every network's design (search_budget: see kBatchSearchBudget)
};

struct ImportCommand {
  std::string format;  // matpower | cigre
  std::string source;  // CASE.m or a CIGRE folder
  std::string output;  // NET.yaml
  ImportOptions common;
  MatpowerImportOptions matpower;
  CigreImportOptions cigre;
};

struct GenerateCommand {
  NetworkGeneratorOptions generator;
  std::size_t count = 1;
  std::uint64_t seed = 1;
  std::string output_dir;
  std::string prefix = "generated";
};

// The network file of a command, read under the global input options: every error thrown as
// InputError (exit 2); the warnings (--allow-outside-range) put in `warnings`, or, in the second
// form, printed on stderr.
[[nodiscard]] Network loadInputNetwork(const GlobalOptions& global, const std::string& path,
                                       std::vector<Diagnostic>& warnings);
[[nodiscard]] Network loadInputNetwork(const GlobalOptions& global, const std::string& path);

// The design options of a command with its --key parsed and every option checked (UsageError).
[[nodiscard]] DesignOptions checkedDesignOptions(const Network& network, DesignOptions options,
                                                 const std::optional<std::string>& key);

[[nodiscard]] int runValidate(const GlobalOptions& global, const ValidateCommand& command);
[[nodiscard]] int runBounds(const GlobalOptions& global, const BoundsCommand& command);
[[nodiscard]] int runSearch(const GlobalOptions& global, const SearchCommand& command);
[[nodiscard]] int runCuts(const GlobalOptions& global, const CutsCommand& command);
[[nodiscard]] int runDesign(const GlobalOptions& global, const DesignCommand& command);
[[nodiscard]] int runSimulate(const GlobalOptions& global, const SimulateCommand& command);
// -o, --html and --csv must name neither the network file nor each other (refuseSameFile).
void refuseReportClashes(const NetworkOutput& io, const std::optional<std::string>& html,
                         const std::optional<std::string>& csv);

[[nodiscard]] int runRun(const GlobalOptions& global, const RunCommand& command);
[[nodiscard]] int runAudit(const GlobalOptions& global, const AuditCommand& command);
[[nodiscard]] int runBatch(const GlobalOptions& global, const BatchCommand& command);
[[nodiscard]] int runImport(const ImportCommand& command);
[[nodiscard]] int runGenerate(const GlobalOptions& global, const GenerateCommand& command);
[[nodiscard]] int runReportCommand(const GlobalOptions& global, const ReportCommand& command);

// report_command.cpp: the HTML of a run report, written atomically; a run report without series.
void writeRunHtml(const nlohmann::ordered_json& run_report, const std::string& path);
void stripSeries(nlohmann::ordered_json& run_report);

}  // namespace cedplan::cli

template <>
struct cedplan::EnumNames<cedplan::cli::BatchStatus> {
  using S = cedplan::cli::BatchStatus;
  static constexpr std::array<EnumName<S>, 6> entries{{{S::Ok, "ok"}, {S::NeedsLargerCedRating, "needs_larger_ced_rating"}, {S::DroopOutOfRange, "droop_out_of_range"}, {S::NoValidConfiguration, "no_valid_configuration"}, {S::InvalidInput, "invalid_input"}, {S::InternalError, "internal_error"}}};
};
