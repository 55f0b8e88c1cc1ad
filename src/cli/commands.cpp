#include "commands.hpp"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <iostream>
#include <thread>

#include "cedplan/analysis/cut_check.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/report/verdict_summary.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/io/configuration_loader.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/model/scenario_range.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/key_line_witness_json.hpp"
#include "cedplan/simulation/key_line_witness.hpp"
#include "cedplan/report/outcome_text.hpp"
#include "cedplan/report/simulation_report.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "cedplan/simulation/simulator.hpp"
#include "cedplan/simulation/verification.hpp"
#include "cli_support.hpp"
#include "interrupt.hpp"
#include "option_binding.hpp"
#include "progress_line.hpp"

namespace cedplan::cli {

namespace {

// Mode all on a network with too many lines for 2^L tests: refused with what to do instead.
void refuseHopelessSearch(const Network& network, const SearchOptions& search, const char* alternative) {
  if (!searchIsHopeless(network, search)) return;
  throw UsageError("search --mode all enumerates up to 2^L key line sets and this network has L = " +
                   std::to_string(network.numLines()) + " lines (limit " + std::to_string(search.max_lines_for_all) +
                   "); use the scalable modes --mode minimal|irreducible, or --force (with --time-limit) to run it "
                   "anyway" + alternative);
}

// Cut check at one instant, with the instant recorded.
nlohmann::ordered_json cutsAt(const Network& network, const Scenario& scenario, double at, const CutCheck& check) {
  nlohmann::ordered_json doc = cutsReport(network, check);
  doc["scenario"] = scenario.name;
  doc["at"] = at;
  return doc;
}

// -o must not name the network file (nor, for run, the --html file; see refuseSameFile).
void refuseOutputOverNetwork(const NetworkOutput& io) {
  if (io.output) refuseSameFile("-o", *io.output, "the network file", io.network);
}

// run -j: as given (at least 1), else one worker per core.
std::size_t scenarioJobs(const std::optional<std::size_t>& jobs) {
  if (jobs && *jobs == 0) throw UsageError("-j: must be at least 1");
  return jobs.value_or(std::max<std::size_t>(std::thread::hardware_concurrency(), 1));
}

OutsideRange outsideRangePolicy(const GlobalOptions& global) {
  return global.allow_outside_range ? OutsideRange::Allow : OutsideRange::Refuse;
}

}  // namespace

void refuseReportClashes(const NetworkOutput& io, const std::optional<std::string>& html,
                         const std::optional<std::string>& csv) {
  refuseOutputOverNetwork(io);
  if (html) {
    refuseSameFile("--html", *html, "the network file", io.network);
    if (io.output) refuseSameFile("-o", *io.output, "--html", *html);
  }
  if (csv) {
    refuseSameFile("--csv", *csv, "the network file", io.network);
    if (io.output) refuseSameFile("-o", *io.output, "--csv", *csv);
    if (html) refuseSameFile("--html", *html, "--csv", *csv);
  }
}

Network loadInputNetwork(const GlobalOptions& global, const std::string& path,
                         std::vector<Diagnostic>& warnings) {
  LoadResult result = readNetworkFile(path, global.limits, outsideRangePolicy(global));
  warnings = std::move(result.warnings);
  if (!result.ok()) throw InputError(std::get<std::vector<Diagnostic>>(std::move(result.value)));
  return std::get<Network>(std::move(result.value));
}

Network loadInputNetwork(const GlobalOptions& global, const std::string& path) {
  std::vector<Diagnostic> warnings;
  try {
    Network network = loadInputNetwork(global, path, warnings);
    for (const Diagnostic& d : warnings) std::cerr << d.format() << "\n";
    return network;
  } catch (const InputError&) {
    for (const Diagnostic& d : warnings) std::cerr << d.format() << "\n";
    throw;
  }
}

DesignOptions checkedDesignOptions(const Network& network, DesignOptions options, const std::optional<std::string>& key) {
  throwOnProblems(optionProblems(options));
  if (key) {
    options.key = parseKeySet(network, *key);
  } else {
    refuseHopelessSearch(network, options.search, " (or give the key lines with --key)");
  }
  return options;
}

int runValidate(const GlobalOptions& global, const ValidateCommand& command) {
  int code = kDone;
  for (const std::string& path : command.networks) {
    const LoadResult result = readNetworkFile(path, global.limits, outsideRangePolicy(global));
    for (const Diagnostic& d : result.warnings) std::cerr << d.format() << "\n";
    if (result.ok()) {
      const Network& net = std::get<Network>(result.value);
      std::size_t outside = 0;
      for (const Scenario& s : net.scenarios()) outside += inputsOutsideRange(net, s).empty() ? 0 : 1;
      writeStdout(
          path + ": ok (" + std::to_string(net.numBuses()) + " buses, " + std::to_string(net.numLines()) +
          " lines, " + std::to_string(net.scenarios().size()) + " scenarios" +
          (outside > 0 ? ", " + std::to_string(outside) + " outside the range (--allow-outside-range)" : "") +
          ")\n");
    } else {
      for (const Diagnostic& d : std::get<std::vector<Diagnostic>>(result.value)) std::cerr << d.format() << "\n";
      code = kBadInput;
    }
  }
  return code;
}

int runBounds(const GlobalOptions& global, const BoundsCommand& command) {
  refuseOutputOverNetwork(command.io);
  const Network network = loadInputNetwork(global, command.io.network);
  const KeyLineSet key = parseKeySet(network, command.key);
  nlohmann::ordered_json doc =
      boundsReport(network, key, command.bounds.method, boundLineFlows(network, key, command.bounds));
  if (command.bounds.method == BoundMethod::Lp || command.bounds.method == BoundMethod::Kvl) doc["capacity_rows"] = command.bounds.capacity_rows;
  emit(doc, command.io.output);
  if (doc["status"] == "unbounded_cycle") std::cerr << "cedplan bounds: unbounded_cycle: " << kUnboundedCycleHint << "\n";
  return kDone;
}

int runSearch(const GlobalOptions& global, const SearchCommand& command) {
  refuseOutputOverNetwork(command.io);
  const Network network = loadInputNetwork(global, command.io.network);
  throwOnProblems(optionProblems(command.search));
  refuseHopelessSearch(network, command.search, "");
  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(global.quiet));
  SearchOptions search = command.search;
  search.progress = Progress(progress);
  // The scalable searches with a rigorous relaxation: the lines a nonlinear witness proves
  // needed are forced without a test (docs/lp-method.md §6), within the same time limit.
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::optional<KeyLineWitness>> witnesses = forceWitnessedLines(network, search);
  const bool witnessed = !witnesses.empty();
  if (witnessed) {
    if (search.time_limit) {
      const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      search.time_limit = std::max(*search.time_limit - spent, 1e-3);
    }
  }
  const SearchResult result = searchKeyLineSets(network, search);
  progress.finish();
  nlohmann::ordered_json doc = searchReport(network, search, result);
  if (witnessed) {
    // The witness of every line of the best set, and of every line a witness proves needed.
    std::vector<LineIndex> shown = search.known_forced;
    const std::vector<KeyLineSet> best = result.minimal();
    if (!best.empty())
      for (const LineIndex l : best.front().lines())
        if (std::find(shown.begin(), shown.end(), l) == shown.end()) shown.push_back(l);
    std::sort(shown.begin(), shown.end());
    doc["witnesses"] = keyLineWitnessesJson(network, witnesses, shown);
  }
  emit(doc, command.io.output);
  return result.interrupted() ? interruptExitCode() : kDone;
}

int runCuts(const GlobalOptions& global, const CutsCommand& command) {
  refuseOutputOverNetwork(command.io);
  const Network network = loadInputNetwork(global, command.io.network);
  const bool explicit_inputs = command.pref || command.pload;
  if (command.scenario && explicit_inputs)
    throw UsageError("cuts: give either --scenario NAME [--at T] or --pref/--pload, not both");
  if (command.at && !command.scenario) throw UsageError("cuts: --at needs --scenario");
  if (explicit_inputs) {
    Injections inputs{std::vector<double>(network.numBuses(), 0.0), std::vector<double>(network.numBuses(), 0.0)};
    if (command.pref) parseBusValues(network, "--pref", *command.pref, inputs.pref);
    if (command.pload) parseBusValues(network, "--pload", *command.pload, inputs.pload);
    emit(cutsReport(network, checkCuts(network, inputs)), command.io.output);
    return kDone;
  }
  if (!command.scenario) throw UsageError("cuts: give --scenario NAME [--at T], or --pref/--pload");
  const Scenario* scenario = network.findScenario(*command.scenario);
  if (scenario == nullptr) throw UsageError("cuts: no scenario named '" + *command.scenario + "' in the network file");
  if (command.at) {
    if (!(*command.at >= 0.0 && *command.at <= scenario->duration))
      throw UsageError("--at: must lie in [0, " + std::to_string(scenario->duration) + "] s");
    const CutCheck check = checkCuts(network, inputsAt(*scenario, network.numBuses(), *command.at));
    emit(cutsAt(network, *scenario, *command.at, check), command.io.output);
    return kDone;
  }
  // No instant given: every piece of the piecewise-constant inputs, the worst reported.
  const ScenarioCutCheck cuts = checkScenarioCuts(network, *scenario);
  const PieceCutCheck& worst_piece = cuts.pieces[cuts.worst];
  nlohmann::ordered_json worst = cutsAt(network, *scenario, worst_piece.at, worst_piece.check);
  nlohmann::ordered_json pieces = nlohmann::ordered_json::array();
  for (const PieceCutCheck& piece : cuts.pieces)
    pieces.push_back({{"at", piece.at},
                      {"loadability", jsonNumber(piece.check.loadability, "loadability")},
                      {"equilibrium_excluded", piece.check.equilibrium_excluded}});
  worst["pieces"] = std::move(pieces);
  emit(worst, command.io.output);
  return kDone;
}

int runDesign(const GlobalOptions& global, const DesignCommand& command) {
  refuseOutputOverNetwork(command.io);
  const Network network = loadInputNetwork(global, command.io.network);
  DesignOptions options = checkedDesignOptions(network, command.design, command.key);
  // The lines a nonlinear witness proves needed are forced without a test (lp-method.md §6).
  if (!options.key) static_cast<void>(forceWitnessedLines(network, options.search));
  ProgressLine progress(progressWanted(global.quiet));  // Ctrl-C kills design as usual
  options.search.progress = Progress(progress);
  RatedDesignOptions rated_options;
  rated_options.fixed_epsilon = command.fixed_epsilon;
  const RatedDesign rated = designByWorstCase(network, options, rated_options);
  // The remedies share the whole command's --time-limit (designByWorstCase took its own deadline).
  DesignOptions remedy_options = options;
  if (options.search.time_limit)
    remedy_options.search.progress = options.search.progress.withTimeLimit(*options.search.time_limit);
  const RemedySearch remedies = remediesFor(network, remedy_options, rated);
  progress.finish();
  const nlohmann::ordered_json report = ratedDesignReport(network, options, rated, remedies);
  emit(report, command.io.output);
  if (!rated.design.valid)
    std::cerr << "cedplan design: no valid configuration: " << designReason(network, rated.design) << "\n";
  else
    std::cerr << "cedplan design: " << ratedDesignSummary(network, rated) << "\n";
  for (const std::string& line : remedyLines(report["remedies"])) std::cerr << "  remedy " << line << "\n";
  if (report.contains("remedies_note")) std::cerr << "  remedies: " << report["remedies_note"].get<std::string>() << "\n";
  return rated.design.valid ? kDone : kNoValidConfiguration;
}

int runSimulate(const GlobalOptions& global, const SimulateCommand& command) {
  refuseOutputOverNetwork(command.io);
  if (command.io.output && command.config) refuseSameFile("-o", *command.io.output, "--config", *command.config);
  const Network network = loadInputNetwork(global, command.io.network);
  if (command.config.has_value() == command.droop_only)
    throw UsageError("simulate: give exactly one of --config CFG.json and --droop-only");
  const Scenario* scenario = network.findScenario(command.scenario);
  if (scenario == nullptr) throw UsageError("simulate: no scenario named '" + command.scenario + "' in the network file");
  throwOnProblems(optionProblems(command.simulation));
  const ControlConfiguration control =
      command.config ? loadConfiguration(*command.config, network, global.limits) : ControlConfiguration{};
  const SimulationResult result = simulate(network, control, *scenario, command.simulation);
  // Options and configuration are checked above; what is left is the scenario's initial.state
  // (frequencies the given angles cannot have): an input error, exit 2.
  if (result.status == SimulationStatus::InvalidInput) throw UsageError("simulate: " + result.message);
  emit(simulationReport(network, control, *scenario, result, command.config ? "ced" : "droop", command.simulation.series),
       command.io.output);
  return kDone;
}

int runRun(const GlobalOptions& global, const RunCommand& command) {
  refuseReportClashes(command.io, command.html, command.csv);
  if (command.config) {
    if (command.io.output) refuseSameFile("-o", *command.io.output, "--config", *command.config);
    if (command.html) refuseSameFile("--html", *command.html, "--config", *command.config);
    if (command.csv) refuseSameFile("--csv", *command.csv, "--config", *command.config);
    if (command.key) throw UsageError("run: --key designs a configuration; --config gives one: not both");
    if (command.job.epsilon) throw UsageError("run: --epsilon sizes a designed configuration; --config gives one: not both");
  }
  const Network network = loadInputNetwork(global, command.io.network);
  MainJobOptions options = command.job;
  if (command.config) options.configuration = loadConfiguration(*command.config, network, global.limits);
  options.design = command.config ? options.design : checkedDesignOptions(network, options.design, command.key);
  throwOnProblems(optionProblems(options));
  throwOnProblems(verificationOptionProblems(options.verification));
  const bool json_series = options.verification.simulation.series;  // --series: the JSON keeps them
  if (command.html) options.verification.simulation.series = true;  // the HTML plots need them
  options.verification.jobs = scenarioJobs(command.jobs);

  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(global.quiet));
  options.progress = Progress(progress);
  const MainJob job = runMainJob(network, options);
  progress.finish();
  nlohmann::ordered_json report =
      runReport(network, options.design, job, options.verification.simulation.series, command.detail);
  if (command.html) writeRunHtml(report, *command.html);
  if (command.csv) writeFileAtomically(*command.csv, lineLoadingCsv(network, job.verification));
  if (command.html && !json_series) stripSeries(report);
  emit(report, command.io.output);
  std::cerr << runSummaryText(network, job);
  if (job.stopped_by == StopCause::Interrupted) return interruptExitCode();
  if (job.interrupted) return kNoValidConfiguration;  // the --time-limit ran out: nothing valid was shown
  return job.verdict == Verdict::Invalid ? kNoValidConfiguration : kDone;
}

}  // namespace cedplan::cli
