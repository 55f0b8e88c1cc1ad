// cedplan command line: a table of subcommands, one library call each, and the exit codes
// of SPEC §11 (0 done, 1 no valid configuration, 2 invalid input or usage, 3 internal error),
// plus 128 + signal (130 for Ctrl-C) when run/search/batch stop on one (docs/progress.md).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cedplan/io/diagnostic.hpp"
#include "cedplan/report/json_report.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace {

using namespace cedplan::cli;

void addNetworkAndOutput(CLI::App& cmd, CommonOptions& common) {
  cmd.add_option("network", common.network, "Network file (YAML format version 1)")->required();
  cmd.add_option("-o,--output", common.output, "Write the JSON here (atomically) instead of stdout");
}

void addDesignOptions(CLI::App& cmd, DesignCommandOptions& design) {
  addNetworkAndOutput(cmd, design.common);
  cmd.add_option("--key", design.key, "Key lines (default: the minimal deployable set from the search)");
  cmd.add_option("--placement", design.placement, "auto | asymmetric | symmetric")->capture_default_str();
  cmd.add_option("--method", design.method, "faithful | tightened | lp")->capture_default_str();
  cmd.add_option("--search-mode", design.search_mode, "Key set search: minimal | irreducible | all")->capture_default_str();
  cmd.add_flag("--no-capacity-rows", design.no_capacity_rows, "lp: drop the |P| <= B*V*V rows");
  cmd.add_option("--threads", design.threads, "Search threads")->capture_default_str();
  cmd.add_option("--gamma-margin", design.gamma_margin, "gamma_max = required x margin")->capture_default_str();
  cmd.add_option("--epsilon", design.epsilon, "Ramp width of eq. (138), 0 < eps < 1")->capture_default_str();
  cmd.add_option("--time-limit", design.time_limit, "Wall-clock limit of the key line search, s (machine-speed dependent)");
  cmd.add_option("--search-budget", design.search_budget,
                 "Work budget of the key line search (tests + B&B nodes): reproducible, no wall-clock default");
  cmd.add_flag("--force", design.force, "Search all subsets even on large networks");
}

void addSimulationOptions(CLI::App& cmd, SimulationCommonOptions& sim) {
  cmd.add_option("--rtol", sim.rtol, "CVODE relative tolerance")->capture_default_str();
  cmd.add_option("--atol", sim.atol, "CVODE absolute tolerance, rad")->capture_default_str();
  cmd.add_flag("--series", sim.series, "Include downsampled time series (t, dw, P_line, P_G, gamma)");
  cmd.add_option("--series-samples", sim.series_samples, "Samples per series")->capture_default_str();
}

int dispatch(int argc, char** argv) {
  CLI::App app{"cedplan: constraint-enforcing droop (CED) design for inverter-based microgrids"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cedplan 0.1.0");
  // Global: valid before or after the subcommand's name (fallthrough hands it up to the app).
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress line on stderr (drawn only when stderr is a terminal)");
  app.fallthrough();

  // Global input limits (docs/reliability.md): before the subcommand's name, or after it.
  std::optional<std::string> max_input_size;
  cedplan::InputLimits limits;
  app.add_option("--max-input-size", max_input_size, "Largest network file read, bytes or 64K/64MiB/1G (default 64MiB)");
  app.add_option("--max-buses", limits.max_buses, "Most buses in a network file")->capture_default_str();
  app.add_option("--max-lines", limits.max_lines, "Most lines in a network file")->capture_default_str();

  ValidateOptions validate;
  auto* validate_cmd = app.add_subcommand("validate", "Check network files; report every error");
  validate_cmd->add_option("networks", validate.networks, "Network files")->required();

  BoundsOptions bounds;
  auto* bounds_cmd = app.add_subcommand("bounds", "Procedure 5.1: line flow bounds for a key line set");
  addNetworkAndOutput(*bounds_cmd, bounds.common);
  bounds_cmd->add_option("--key", bounds.key, "Key lines, comma-separated line ids (default: none)");
  bounds_cmd->add_option("--method", bounds.method, "faithful | tightened | lp")->capture_default_str();
  bounds_cmd->add_flag("--no-capacity-rows", bounds.no_capacity_rows, "lp: drop the |P| <= B*V*V rows");

  SearchCommandOptions search;
  auto* search_cmd = app.add_subcommand("search", "Procedure 5.2: constraint-satisficing key line sets");
  addNetworkAndOutput(*search_cmd, search.common);
  search_cmd->add_option("--mode", search.mode, "all | irreducible | minimal")->capture_default_str();
  search_cmd->add_option("--method", search.method, "faithful | tightened | lp")->capture_default_str();
  search_cmd->add_flag("--deployable", search.deployable, "Only key sets that admit a Definition 6.6 placement");
  search_cmd->add_flag("--no-capacity-rows", search.no_capacity_rows, "lp: drop the |P| <= B*V*V rows");
  search_cmd->add_option("--threads", search.threads, "Worker threads (results do not depend on it)")->capture_default_str();
  search_cmd->add_option("--time-limit", search.time_limit, "Stop after S seconds (result marked incomplete; machine-speed dependent)");
  search_cmd->add_option("--search-budget", search.search_budget,
                         "Stop after N units of work (tests + B&B nodes): reproducible, no wall-clock default");
  search_cmd->add_flag("--force", search.force, "Run --mode all even where 2^L subsets are hopeless");

  CutsOptions cuts;
  auto* cuts_cmd = app.add_subcommand("cuts", "Theorem 3.1: cut check, loadability and critical cut");
  addNetworkAndOutput(*cuts_cmd, cuts.common);
  cuts_cmd->add_option("--scenario", cuts.scenario, "Take inputs from this scenario of the file");
  cuts_cmd->add_option("--at", cuts.at, "Instant of the scenario, s (default: the worst piece)");
  cuts_cmd->add_option("--pref", cuts.pref, "Explicit P_Ref: BUS=VALUE,...");
  cuts_cmd->add_option("--pload", cuts.pload, "Explicit P0_L: BUS=VALUE,...");

  DesignCommandOptions design;
  auto* design_cmd = app.add_subcommand("design", "Key lines, CED placement and gamma_max: a validated configuration");
  addDesignOptions(*design_cmd, design);

  SimulateCommandOptions simulate;
  auto* simulate_cmd = app.add_subcommand("simulate", "Verification simulation of one scenario (CVODE)");
  addNetworkAndOutput(*simulate_cmd, simulate.common);
  simulate_cmd->add_option("--config", simulate.config, "Configuration from `cedplan design -o CFG.json`");
  simulate_cmd->add_flag("--droop-only", simulate.droop_only, "Plain droop everywhere (no CED)");
  simulate_cmd->add_option("--scenario", simulate.scenario, "Scenario of the network file")->required();
  addSimulationOptions(*simulate_cmd, simulate.simulation);

  RunCommandOptions run;
  auto* run_cmd = app.add_subcommand("run", "Main job: design, then verify every scenario under CED and plain droop");
  addDesignOptions(*run_cmd, run.design);
  addSimulationOptions(*run_cmd, run.simulation);
  run_cmd->add_option("--samples", run.samples, "Random points of the range to verify")->capture_default_str();
  run_cmd->add_option("--seed", run.seed, "Seed of the random points")->capture_default_str();
  run_cmd->add_flag("--no-stress", run.no_stress, "Skip the per-line stress extremes");
  run_cmd->add_option("--duration", run.duration, "Length of generated scenarios, s (default: from the slowest mode)");
  run_cmd->add_option("--html", run.html, "Also write the HTML report here (collects the time series for its plots)");

  BatchCommandOptions batch;
  auto* batch_cmd = app.add_subcommand("batch", "Design many networks: one JSON line each (resumable, shardable)");
  batch_cmd->add_option("networks", batch.files, "Network files");
  batch_cmd->add_option("--list", batch.list, "File listing network paths, one per line");
  batch_cmd->add_option("-j,--jobs", batch.jobs, "Networks designed in parallel")->capture_default_str();
  batch_cmd->add_option("--shard", batch.shard, "Only shard i of n (i/n, 1-based), e.g. a Slurm array task");
  batch_cmd->add_option("-o,--output", batch.output, "JSON Lines output; existing lines are kept and skipped")->required();
  batch_cmd->add_option("--placement", batch.design.placement, "auto | asymmetric | symmetric")->capture_default_str();
  batch_cmd->add_option("--method", batch.design.method, "faithful | tightened | lp")->capture_default_str();
  batch_cmd->add_option("--search-mode", batch.design.search_mode, "minimal | irreducible | all")->capture_default_str();
  batch_cmd->add_flag("--no-capacity-rows", batch.design.no_capacity_rows, "lp: drop the |P| <= B*V*V rows");
  batch_cmd->add_option("--gamma-margin", batch.design.gamma_margin, "gamma_max = required x margin")->capture_default_str();
  batch_cmd->add_option("--epsilon", batch.design.epsilon, "Ramp width of eq. (138)")->capture_default_str();
  batch_cmd->add_option("--search-budget", batch.design.search_budget,
                        "Work budget of each key line search, tests + B&B nodes (default 10000, reproducible)");
  batch_cmd->add_option("--time-limit", batch.design.time_limit, "Wall-clock limit of each key line search, s (machine-speed dependent; none by default)");
  batch_cmd->add_flag("--force", batch.design.force, "Search all subsets even on large networks");

  ImportCommandOptions import;
  auto* import_cmd = app.add_subcommand("import", "Convert MATPOWER or CIGRE benchmark data to a network file");
  import_cmd->add_option("format", import.format, "matpower | cigre")->required();
  import_cmd->add_option("source", import.source, "CASE.m, or a folder of CIGRE CSV tables")->required();
  import_cmd->add_option("-o,--output", import.output, "Network file to write")->required();
  import_cmd->add_flag("--include-out-of-service", import.include_out_of_service, "Also status-0 branches / open switches");
  import_cmd->add_option("--load-range", import.load_range, "pl_max = factor x load")->capture_default_str();
  import_cmd->add_flag("--slack-as-infinite", import.slack_as_infinite, "Reference bus / external grid becomes an infinite bus");
  import_cmd->add_option("--droop-gain", import.droop_gain, "R at every inverter, rad/s per p.u.")->capture_default_str();
  import_cmd->add_option("--inverter-d-load", import.inverter_d_load, "D' at inverter buses")->capture_default_str();
  import_cmd->add_option("--network-d-load", import.network_d_load, "D' at network buses (> 0)")->capture_default_str();
  import_cmd->add_option("--unrated-pmax-fraction", import.unrated_pmax_fraction, "pmax / C for unrated branches")->capture_default_str();
  import_cmd->add_option("--pmax-clamp-fraction", import.pmax_clamp_fraction, "pmax / C where the rating is >= C")->capture_default_str();
  import_cmd->add_flag("--use-case-voltage", import.use_case_voltage, "MATPOWER: V = Vm of the case instead of 1.0");
  import_cmd->add_option("--storage-at-loads", import.storage_at_loads,
                         "MATPOWER: load buses get a storage inverter of range +-F*Pd (0 = passive)")->capture_default_str();
  import_cmd->add_option("--base-mva", import.base_mva, "CIGRE: per-unit base power, MVA")->capture_default_str();
  import_cmd->add_option("--der", import.der, "CIGRE MV: none | pv_wind | all")->capture_default_str();

  GenerateCommandOptions generate;
  auto* generate_cmd = app.add_subcommand("generate", "Random candidate topologies (trees / meshes) for sweeps");
  generate_cmd->add_option("--buses", generate.buses, "Buses per network")->capture_default_str();
  generate_cmd->add_option("--extra-lines", generate.extra_lines, "Lines beyond a spanning tree (0 = radial)")->capture_default_str();
  generate_cmd->add_option("--count", generate.count, "Networks to write")->capture_default_str();
  generate_cmd->add_option("--seed", generate.seed, "Seed of the first network (then seed+1, ...)")->capture_default_str();
  generate_cmd->add_option("--network-fraction", generate.network_fraction, "Share of passive buses")->capture_default_str();
  generate_cmd->add_flag("--infinite-bus", generate.infinite_bus, "Bus 1 is a stiff grid connection");
  generate_cmd->add_option("--prefix", generate.prefix, "File and network name prefix")->capture_default_str();
  generate_cmd->add_option("-o,--output", generate.output_dir, "Folder to write into")->required();

  ReportCommandOptions report;
  auto* report_cmd = app.add_subcommand("report", "HTML report (diagram, tables, plots) of a `run` JSON report");
  report_cmd->add_option("report", report.input, "REPORT.json of `cedplan run` (with --series for the plots)")->required();
  report_cmd->add_option("-o,--output", report.output, "Write the HTML here (atomically) instead of stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kDone : kBadInput;
  }

  search.common.quiet = design.common.quiet = run.design.common.quiet = batch.quiet = quiet;
  if (max_input_size) limits.max_bytes = parseByteSize("--max-input-size", *max_input_size);
  if (limits.max_buses == 0 || limits.max_lines == 0) throw UsageError("--max-buses, --max-lines: must be at least 1");
  validate.limits = bounds.common.limits = search.common.limits = cuts.common.limits = design.common.limits =
      simulate.common.limits = run.design.common.limits = batch.design.common.limits = limits;
  if (validate_cmd->parsed()) return runValidate(validate);
  if (bounds_cmd->parsed()) return runBounds(bounds);
  if (search_cmd->parsed()) return runSearch(search);
  if (cuts_cmd->parsed()) return runCuts(cuts);
  if (design_cmd->parsed()) return runDesign(design);
  if (simulate_cmd->parsed()) return runSimulate(simulate);
  if (batch_cmd->parsed()) return runBatch(batch);
  if (import_cmd->parsed()) return runImport(import);
  if (generate_cmd->parsed()) return runGenerate(generate);
  if (report_cmd->parsed()) return runReportCommand(report);
  if (run_cmd->parsed()) {
    run.epsilon_given = run_cmd->count("--epsilon") > 0;
    run.json_series = run.simulation.series;
    if (run.html) run.simulation.series = true;
    return runRun(run);
  }
  return kBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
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
