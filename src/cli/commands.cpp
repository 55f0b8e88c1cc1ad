#include "commands.hpp"

#include <cmath>
#include <iostream>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/io/configuration_loader.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/simulation_report.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "cedplan/simulation/verification.hpp"
#include "cedplan/report/json_report.hpp"
#include "cli_support.hpp"
#include "interrupt.hpp"
#include "progress_line.hpp"

namespace cedplan::cli {

namespace {

BoundMethod boundMethod(const std::string& text) {
  const auto method = parseBoundMethod(text);
  if (!method) throw UsageError("--method: '" + text + "' is not one of faithful, tightened, lp");
  return *method;
}

PlacementPolicy placementPolicy(const std::string& text) {
  if (text == "auto") return PlacementPolicy::Auto;
  if (text == "asymmetric") return PlacementPolicy::Asymmetric;
  if (text == "symmetric") return PlacementPolicy::Symmetric;
  throw UsageError("--placement: '" + text + "' is not one of auto, asymmetric, symmetric");
}

SearchOptions searchOptions(const std::string& mode, const std::string& method, std::optional<double> time_limit,
                            std::optional<std::uint64_t> search_budget, bool force, bool deployable,
                            std::size_t threads) {
  const auto parsed = parseSearchMode(mode);
  if (!parsed) throw UsageError("--mode: '" + mode + "' is not one of all, irreducible, minimal");
  if (time_limit && !(*time_limit > 0.0 && std::isfinite(*time_limit)))
    throw UsageError("--time-limit: must be a positive number of seconds");
  if (search_budget && *search_budget == 0) throw UsageError("--search-budget: must be at least 1");
  if (threads == 0) throw UsageError("--threads: must be at least 1");
  SearchOptions options;
  options.mode = *parsed;
  options.method = boundMethod(method);
  options.time_limit_s = time_limit;
  options.work_limit = search_budget;
  options.force = force;
  options.deployable = deployable;
  options.threads = threads;
  return options;
}

// Cut check at one instant, with the instant recorded.
nlohmann::ordered_json cutsAt(const Network& network, const Scenario& scenario, double at, const CutCheck& check) {
  nlohmann::ordered_json doc = cutsReport(network, check);
  doc["scenario"] = scenario.name;
  doc["at"] = at;
  return doc;
}

}  // namespace

int runValidate(const ValidateOptions& options) {
  int code = kDone;
  for (const std::string& path : options.networks) {
    const LoadResult result = readNetworkFile(path, options.limits);
    if (result.ok()) {
      const Network& net = std::get<Network>(result.value);
      std::cout << path << ": ok (" << net.numBuses() << " buses, " << net.numLines() << " lines, "
                << net.scenarios().size() << " scenarios)\n";
    } else {
      for (const Diagnostic& d : std::get<std::vector<Diagnostic>>(result.value)) std::cerr << d.format() << "\n";
      code = kBadInput;
    }
  }
  return code;
}

int runBounds(const BoundsOptions& options) {
  const Network network = loadNetwork(options.common.network, options.common.limits);
  const KeyLineSet key = parseKeySet(network, options.key);
  const BoundMethod method = boundMethod(options.method);
  nlohmann::ordered_json doc =
      boundsReport(network, key, method, boundLineFlows(network, key, BoundOptions{method, !options.no_capacity_rows}));
  if (method == BoundMethod::Lp) doc["capacity_rows"] = !options.no_capacity_rows;
  emit(doc, options.common.output);
  return kDone;
}

int runSearch(const SearchCommandOptions& options) {
  const Network network = loadNetwork(options.common.network, options.common.limits);
  SearchOptions search = searchOptions(options.mode, options.method, options.time_limit, options.search_budget, options.force,
                                       options.deployable, options.threads);
  search.capacity_rows = !options.no_capacity_rows;
  if (const auto refusal = searchRefusal(network, search)) throw UsageError(*refusal);
  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(options.common.quiet));
  search.progress = Progress(progress);
  const SearchResult result = searchKeyLineSets(network, search);
  progress.finish();
  emit(searchReport(network, search, result), options.common.output);
  return result.interrupted ? interruptExitCode() : kDone;
}

int runCuts(const CutsOptions& options) {
  const Network network = loadNetwork(options.common.network, options.common.limits);
  const bool explicit_inputs = options.pref || options.pload;
  if (options.scenario && explicit_inputs)
    throw UsageError("cuts: give either --scenario NAME [--at T] or --pref/--pload, not both");
  if (options.at && !options.scenario) throw UsageError("cuts: --at needs --scenario");
  if (explicit_inputs) {
    Injections inputs{std::vector<double>(network.numBuses(), 0.0), std::vector<double>(network.numBuses(), 0.0)};
    if (options.pref) parseBusValues(network, "--pref", *options.pref, inputs.pref);
    if (options.pload) parseBusValues(network, "--pload", *options.pload, inputs.pload);
    emit(cutsReport(network, checkCuts(network, inputs)), options.common.output);
    return kDone;
  }
  if (!options.scenario) throw UsageError("cuts: give --scenario NAME [--at T], or --pref/--pload");
  const Scenario* scenario = network.findScenario(*options.scenario);
  if (scenario == nullptr) throw UsageError("cuts: no scenario named '" + *options.scenario + "' in the network file");
  if (options.at) {
    if (!(*options.at >= 0.0 && *options.at <= scenario->duration))
      throw UsageError("--at: must lie in [0, " + std::to_string(scenario->duration) + "] s");
    const CutCheck check = checkCuts(network, inputsAt(*scenario, network.numBuses(), *options.at));
    emit(cutsAt(network, *scenario, *options.at, check), options.common.output);
    return kDone;
  }
  // No instant given: check every piece of the piecewise-constant inputs, report the worst.
  std::vector<double> instants{0.0};
  for (const ScenarioStep& step : scenario->steps) instants.push_back(step.at);
  nlohmann::ordered_json worst;
  nlohmann::ordered_json pieces = nlohmann::ordered_json::array();
  double worst_loadability = INFINITY;
  for (const double at : instants) {
    const CutCheck check = checkCuts(network, inputsAt(*scenario, network.numBuses(), at));
    pieces.push_back({{"at", at},
                      {"loadability", jsonNumber(check.loadability, "loadability")},
                      {"equilibrium_excluded", check.equilibrium_excluded}});
    if (worst.is_null() || check.loadability < worst_loadability) {
      worst = cutsAt(network, *scenario, at, check);
      worst_loadability = check.loadability;
    }
  }
  worst["pieces"] = std::move(pieces);
  emit(worst, options.common.output);
  return kDone;
}

DesignOptions designOptions(const Network& network, const DesignCommandOptions& options) {
  DesignOptions design_options;
  design_options.method = boundMethod(options.method);
  design_options.capacity_rows = !options.no_capacity_rows;
  design_options.placement = placementPolicy(options.placement);
  design_options.gamma_margin = options.gamma_margin;
  design_options.epsilon = options.epsilon;
  for (const std::string& problem : designOptionProblems(design_options)) throw UsageError(problem);
  if (options.key) {
    design_options.key = parseKeySet(network, *options.key);
  } else {
    design_options.search = searchOptions(options.search_mode, options.method, options.time_limit, options.search_budget, options.force,
                                          /*deployable=*/true, options.threads);
    if (const auto refusal = searchRefusal(network, design_options.search))
      throw UsageError(*refusal + " (or give the key lines with --key)");
  }
  return design_options;
}

SimulationOptions simulationOptions(const SimulationCommonOptions& options) {
  SimulationOptions sim;
  sim.rtol = options.rtol;
  sim.atol = options.atol;
  if (options.series) {
    if (options.series_samples < 2) throw UsageError("--series-samples: must be at least 2");
    sim.max_samples = options.series_samples;
  }
  for (const std::string& problem : simulationOptionProblems(sim)) throw UsageError(problem);
  return sim;
}

int runDesign(const DesignCommandOptions& options) {
  const Network network = loadNetwork(options.common.network, options.common.limits);
  DesignOptions design_options = designOptions(network, options);
  ProgressLine progress(progressWanted(options.common.quiet));  // Ctrl-C kills design as usual
  design_options.search.progress = Progress(progress);
  const Design design = designConfiguration(network, design_options);
  progress.finish();
  emit(designReport(network, design_options, design), options.common.output);
  if (!design.valid) {
    std::cerr << "cedplan design: no valid configuration: " << design.reason << "\n";
    return kNoValidConfiguration;
  }
  return kDone;
}

int runSimulate(const SimulateCommandOptions& options) {
  const Network network = loadNetwork(options.common.network, options.common.limits);
  if (options.config.has_value() == options.droop_only)
    throw UsageError("simulate: give exactly one of --config CFG.json and --droop-only");
  const Scenario* scenario = network.findScenario(options.scenario);
  if (scenario == nullptr) throw UsageError("simulate: no scenario named '" + options.scenario + "' in the network file");
  const SimulationOptions sim = simulationOptions(options.simulation);
  const ControlConfiguration control =
      options.config ? loadConfiguration(*options.config, network) : ControlConfiguration{};
  const SimulationResult result = simulate(network, control, *scenario, sim);
  emit(simulationReport(network, control, *scenario, result, options.config ? "ced" : "droop", options.simulation.series),
       options.common.output);
  return kDone;
}

int runRun(const RunCommandOptions& options) {
  const Network network = loadNetwork(options.design.common.network, options.design.common.limits);
  MainJobOptions job_options;
  job_options.design = designOptions(network, options.design);
  if (options.epsilon_given) job_options.fixed_epsilon = options.design.epsilon;
  VerificationOptions& verification = job_options.verification;
  verification.simulation = simulationOptions(options.simulation);
  verification.samples = options.samples;
  verification.seed = options.seed;
  verification.stress = !options.no_stress;
  verification.duration = options.duration;
  for (const std::string& problem : verificationOptionProblems(verification)) throw UsageError(problem);

  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(options.design.common.quiet));
  job_options.progress = Progress(progress);
  const MainJob job = runMainJob(network, job_options);
  progress.finish();
  nlohmann::ordered_json report = runReport(network, job_options.design, job, options.simulation.series);
  if (options.html) writeRunHtml(report, *options.html);
  if (options.html && !options.json_series) stripSeries(report);
  emit(report, options.design.common.output);
  std::cerr << runSummaryText(network, job);
  if (job.interrupted) return interruptExitCode();
  return job.verdict == Verdict::Invalid ? kNoValidConfiguration : kDone;
}

}  // namespace cedplan::cli
