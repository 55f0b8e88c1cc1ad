// cedplan command line: a table of subcommands, one library call each, and the exit codes
// of SPEC §11 (0 done, 1 no valid configuration, 2 invalid input or usage, 3 internal error),
// plus 128 + signal (130 for Ctrl-C) when run/search/batch stop on one (docs/progress.md).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cedplan/io/diagnostic.hpp"
#include "cedplan/model/worker_pool.hpp"
#include "cedplan/report/json_report.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "option_binding.hpp"

namespace {

using namespace cedplan;
using namespace cedplan::cli;

void addNetworkAndOutput(CLI::App& cmd, NetworkOutput& io) {
  cmd.add_option("network", io.network, "Network file (YAML format version 1)")->required();
  cmd.add_option("-o,--output", io.output, "Write the JSON here (atomically) instead of stdout");
}

void addKey(CLI::App& cmd, std::optional<std::string>& key) {
  cmd.add_option("--key", key, "Key lines (default: the minimal deployable set from the search)");
}

int dispatch(int argc, char** argv) {
  CLI::App app{"cedplan: constraint-enforcing droop (CED) design for inverter-based microgrids"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cedplan 0.1.0");
  // Global: valid before or after the subcommand's name (fallthrough hands it up to the app).
  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "No progress line on stderr (drawn only when stderr is a terminal)");
  app.fallthrough();
  // Global input limits (docs/reliability.md): before the subcommand's name, or after it.
  std::optional<std::string> max_input_size;
  app.add_option("--max-input-size", max_input_size, "Largest network file read, bytes or 64K/64MiB/1G (default 64MiB)");
  app.add_option("--max-buses", global.limits.max_buses, "Most buses in a network file")->capture_default_str();
  app.add_option("--max-lines", global.limits.max_lines, "Most lines in a network file")->capture_default_str();
  app.add_flag(
      "--allow-outside-range", global.allow_outside_range,
      "Run scenarios whose inputs leave the declared range (warnings, not errors; marked outside_range)");

  ValidateCommand validate;
  auto* validate_cmd = app.add_subcommand("validate", "Check network files; report every error");
  validate_cmd->add_option("networks", validate.networks, "Network files")->required();

  BoundsCommand bounds;
  auto* bounds_cmd = app.add_subcommand("bounds", "Procedure 5.1: line flow bounds for a key line set");
  addNetworkAndOutput(*bounds_cmd, bounds.io);
  bounds_cmd->add_option("--key", bounds.key, "Key lines, comma-separated line ids (default: none)");
  bindOptions(*bounds_cmd, bounds.bounds);

  SearchCommand search;
  auto* search_cmd = app.add_subcommand("search", "Procedure 5.2: constraint-satisficing key line sets");
  addNetworkAndOutput(*search_cmd, search.io);
  bindOptions(*search_cmd, search.search);

  CutsCommand cuts;
  auto* cuts_cmd = app.add_subcommand("cuts", "Theorem 3.1: cut check, loadability and critical cut");
  addNetworkAndOutput(*cuts_cmd, cuts.io);
  cuts_cmd->add_option("--scenario", cuts.scenario, "Take inputs from this scenario of the file");
  cuts_cmd->add_option("--at", cuts.at, "Instant of the scenario, s (default: the worst piece)");
  cuts_cmd->add_option("--pref", cuts.pref, "Explicit P_Ref: BUS=VALUE,...");
  cuts_cmd->add_option("--pload", cuts.pload, "Explicit P0_L: BUS=VALUE,...");

  DesignCommand design;
  auto* design_cmd = app.add_subcommand("design", "Key lines, CED placement and gamma_max: a validated configuration");
  addNetworkAndOutput(*design_cmd, design.io);
  addKey(*design_cmd, design.key);
  bindOptions(*design_cmd, design.design);

  SimulateCommand simulate;
  auto* simulate_cmd = app.add_subcommand("simulate", "Verification simulation of one scenario (CVODE)");
  addNetworkAndOutput(*simulate_cmd, simulate.io);
  simulate_cmd->add_option("--config", simulate.config,
                           "Configuration file {\"control\": [...]} (docs/file-format.md), or `cedplan design -o CFG.json`");
  simulate_cmd->add_flag("--droop-only", simulate.droop_only, "Plain droop everywhere (no CED)");
  simulate_cmd->add_option("--scenario", simulate.scenario, "Scenario of the network file")->required();
  bindOptions(*simulate_cmd, simulate.simulation);

  RunCommand run;
  auto* run_cmd = app.add_subcommand("run", "Main job: design, then verify every scenario under CED and plain droop");
  addNetworkAndOutput(*run_cmd, run.io);
  addKey(*run_cmd, run.key);
  bindOptions(*run_cmd, run.job);
  run_cmd->add_option("--config", run.config,
                      "Verify this configuration (docs/file-format.md) instead of designing one; no --key then");
  run_cmd->add_option("--html", run.html, "Also write the HTML report here (collects the time series for its plots)");
  run_cmd->add_option("--csv", run.csv, "Also write the line loading table (CED and plain droop) here as CSV");
  run_cmd->add_option("-j,--jobs", run.jobs, "Scenarios verified in parallel (default: the number of cores)");
  run_cmd->add_option("--detail", run.detail,
                      "Per-line and per-bus results in the JSON: summary (only the scenarios deciding the verdict) or full")
      ->transform(enumTransformer<ReportDetail>())
      ->default_str(toString(run.detail));

  AuditCommand audit;
  auto* audit_cmd = app.add_subcommand("audit", "An existing network's synchronization margins over its whole range (N-1 too)");
  addNetworkAndOutput(*audit_cmd, audit.io);
  bindOptions(*audit_cmd, audit.audit, {"threads"});
  audit_cmd->add_option("-j,--jobs", audit.audit.threads, "Worker threads for N-1 and the witnesses")->capture_default_str();
  audit_cmd->add_flag("--no-witness", audit.no_witness, "No nonlinear witness (equilibria at the worst-case corners)");
  audit_cmd->add_option("--html", audit.html, "Also write the HTML page (ranked table, diagram coloured by loading) here");
  audit_cmd->add_option("--csv", audit.csv, "Also write the per-line table here as CSV");

  BatchCommand batch;
  batch.design.search.search_budget = kBatchSearchBudget;
  auto* batch_cmd = app.add_subcommand("batch", "Design many networks: one JSON line each (resumable, shardable)");
  batch_cmd->add_option("networks", batch.files, "Network files");
  batch_cmd->add_option("--list", batch.list, "File listing network paths, one per line");
  batch_cmd->add_option("-j,--jobs", batch.jobs, "Networks designed in parallel")->capture_default_str();
  batch_cmd->add_option("--shard", batch.shard, "Only shard i of n (i/n, 1-based), e.g. a Slurm array task");
  batch_cmd->add_option("-o,--output", batch.output, "JSON Lines output; existing lines are kept and skipped")->required();
  batch_cmd->add_flag("--force-resume", batch.force_resume,
                      "Continue an OUT written with other design options (its rows are kept as they are)");
  bindOptions(*batch_cmd, batch.design, {"threads"});

  ImportCommand import;
  auto* import_cmd = app.add_subcommand("import", "Convert MATPOWER or CIGRE benchmark data to a network file");
  import_cmd->add_option("format", import.format, "matpower | cigre")->required();
  import_cmd->add_option("source", import.source, "CASE.m, or a folder of CIGRE CSV tables")->required();
  import_cmd->add_option("-o,--output", import.output, "Network file to write")->required();
  bindOptions(*import_cmd, import.common);
  bindOptions(*import_cmd, import.matpower);
  bindOptions(*import_cmd, import.cigre);

  GenerateCommand generate;
  auto* generate_cmd = app.add_subcommand("generate", "Random candidate topologies (trees / meshes) for sweeps");
  bindOptions(*generate_cmd, generate.generator);
  generate_cmd->add_option("--count", generate.count, "Networks to write")->capture_default_str();
  generate_cmd->add_option("--seed", generate.seed, "Seed of the first network (then seed+1, ...)")->capture_default_str();
  generate_cmd->add_option("--prefix", generate.prefix, "File and network name prefix")->capture_default_str();
  generate_cmd->add_option("-o,--output", generate.output_dir, "Folder to write into")->required();

  ReportCommand report;
  auto* report_cmd = app.add_subcommand("report", "HTML report (diagram, tables, plots) of a `run` JSON report");
  report_cmd->add_option("report", report.input, "REPORT.json of `cedplan run` (with --series for the plots)")->required();
  report_cmd->add_option("-o,--output", report.output, "Write the HTML here (atomically) instead of stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kDone : kBadInput;
  }

  if (max_input_size) global.limits.max_bytes = parseByteSize("--max-input-size", *max_input_size);
  if (global.limits.max_buses == 0 || global.limits.max_lines == 0)
    throw UsageError("--max-buses, --max-lines: must be at least 1");
  if (validate_cmd->parsed()) return runValidate(global, validate);
  if (bounds_cmd->parsed()) return runBounds(global, bounds);
  if (search_cmd->parsed()) return runSearch(global, search);
  if (cuts_cmd->parsed()) return runCuts(global, cuts);
  if (design_cmd->parsed()) {
    design.fixed_epsilon = design_cmd->count("--epsilon") > 0;  // given: no epsilon search
    return runDesign(global, design);
  }
  if (simulate_cmd->parsed()) return runSimulate(global, simulate);
  if (run_cmd->parsed()) return runRun(global, run);
  if (audit_cmd->parsed()) return runAudit(global, audit);
  if (batch_cmd->parsed()) {
    // A --time-limit given alone replaces the default work budget (machine time, as asked).
    if (batch_cmd->count("--time-limit") > 0 && batch_cmd->count("--search-budget") == 0)
      batch.design.search.search_budget.reset();
    return runBatch(global, batch);
  }
  if (import_cmd->parsed()) {
    import.common.limits = global.limits;
    return runImport(import);
  }
  if (generate_cmd->parsed()) return runGenerate(global, generate);
  if (report_cmd->parsed()) return runReportCommand(global, report);
  return kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int code = dispatch(argc, argv);
    finishStdout();
    return code;
  } catch (const cedplan::ThreadStartError& e) {
    std::cerr << "cedplan: error: " << e.what() << "; give fewer workers (-j, --threads)\n";
    return kBadInput;
  } catch (const cedplan::OutputFileError& e) {
    std::cerr << "cedplan: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const cedplan::InputError& e) {
    for (const cedplan::Diagnostic& d : e.diagnostics()) std::cerr << d.format() << "\n";
    return kBadInput;
  } catch (const UsageError& e) {
    std::cerr << "cedplan: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const cedplan::NumericalError& e) {
    std::cerr << "cedplan: numerical error: " << e.what() << "\n";
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << "cedplan: internal error: " << e.what() << "\n";
    return kInternalError;
  }
}
