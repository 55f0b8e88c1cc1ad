#include "cedplan/report/simulation_report.hpp"

#include "cedplan/report/outcome_text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cedplan/model/scenario_range.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/run_detail.hpp"
#include "cedplan/report/verdict_summary.hpp"
#include "cedplan/simulation/tolerances.hpp"

namespace cedplan {

using json = nlohmann::ordered_json;

namespace {

bool isLossy(const Network& network) { return !network.isLossless(); }

// Rows of a flattened series block as arrays.
json seriesRows(const std::vector<double>& block, std::size_t width, const char* what) {
  json rows = json::array();
  for (std::size_t i = 0; width > 0 && i + width <= block.size(); i += width) {
    json row = json::array();
    for (std::size_t j = 0; j < width; ++j) row.push_back(jsonNumber(block[i + j], what));
    rows.push_back(std::move(row));
  }
  return rows;
}

json seriesJson(const Network& network, const ControlConfiguration& control, const TimeSeries& s) {
  json out;
  json time = json::array();
  for (const double t : s.time) time.push_back(jsonNumber(t, "series.t"));
  out["t"] = std::move(time);
  json bus_ids = json::array();
  for (const Bus& b : network.buses()) bus_ids.push_back(b.id);
  out["buses"] = std::move(bus_ids);
  out["delta_omega"] = seriesRows(s.delta_omega, network.numBuses(), "series.delta_omega");
  json line_ids = json::array();
  for (const Line& l : network.lines()) line_ids.push_back(l.id);
  out["lines"] = std::move(line_ids);
  out["p_line"] = seriesRows(s.flow, network.numLines(), "series.p_line");
  out["p_line_to"] = seriesRows(s.flow_to, network.numLines(), "series.p_line_to");
  out["inverters"] = busIdsJson(network, s.inverters);
  out["p_g"] = seriesRows(s.pg, s.inverters.size(), "series.p_g");
  json ced = json::array();
  for (const CedControl& c : control.ced)
    ced.push_back(network.bus(c.bus).id + "@" + (c.law == CedLaw::AllIncident ? "all" : network.line(c.line).id));
  out["ced"] = std::move(ced);
  out["gamma"] = seriesRows(s.gamma, control.ced.size(), "series.gamma");
  return out;
}

// The network itself, for the HTML report's diagram: bus kinds and ranges, line ends and limits.
json topologyJson(const Network& network) {
  json buses = json::array();
  for (const Bus& b : network.buses())
    buses.push_back({{"id", b.id}, {"kind", toString(b.kind)}, {"pg_min", jsonNumber(b.pg_min, "pg_min")},
                     {"pg_max", jsonNumber(b.pg_max, "pg_max")}, {"pl_max", jsonNumber(b.pl_max, "pl_max")}});
  json lines = json::array();
  for (const Line& l : network.lines())
    lines.push_back({{"id", l.id}, {"from", network.bus(l.from).id}, {"to", network.bus(l.to).id},
                     {"B", jsonNumber(l.susceptance, "B")}, {"pmax", jsonNumber(l.pmax, "pmax")}});
  return {{"buses", std::move(buses)}, {"lines", std::move(lines)}};
}

constexpr double kFlowViolationTolerance = 1e-3;  // SPEC §9 / issue: violations beyond 0.1 %

// The inputs of a scenario outside the declared range (scenario_range.hpp), one object each.
json outsideRangeJson(const Network& network, const std::vector<OutsideRangeInput>& inputs) {
  json out = json::array();
  for (const OutsideRangeInput& x : inputs)
    out.push_back({{"step", x.step ? json(*x.step) : json(nullptr)},
                   {"at", x.at},
                   {"input", toString(x.input)},
                   {"bus", network.bus(x.bus).id},
                   {"value", x.value},
                   {"range", {jsonNumber(x.range.min, "range.min"), jsonNumber(x.range.max, "range.max")}},
                   {"named", x.named}});
  return out;
}

// `"outside_range": true` and the inputs, when there are any (--allow-outside-range).
void markOutsideRange(json& doc, const Network& network, const std::vector<OutsideRangeInput>& inputs) {
  if (inputs.empty()) return;
  doc["outside_range"] = true;
  doc["inputs_outside_range"] = outsideRangeJson(network, inputs);
}

// What a run did as a whole, up to Δω_COM: the head of both the full document and the summary
// (which leaves out the phase slip's bus groups).
json runHead(const Network& network, const Scenario& scenario, const std::vector<OutsideRangeInput>& outside_range,
             const SimulationResult& r, const std::string& control_label, bool bus_groups) {
  json doc;
  doc["command"] = "simulate";
  doc["network"] = network.name();
  doc["scenario"] = scenario.name;
  markOutsideRange(doc, network, outside_range);
  doc["control"] = control_label;
  doc["status"] = toString(r.status);
  if (!r.message.empty()) doc["message"] = r.message;
  if (isLossy(network))
    doc["lossy_note"] = lossyRunNote();
  doc["start"] = r.given_start ? "given_state" : "steady_state";
  doc["end_time"] = jsonNumber(r.end_time, "end_time");
  doc["nominal_duration"] = jsonNumber(r.extension.nominal_duration, "nominal_duration");
  doc["extended_to"] = r.extension.extended_to ? jsonNumber(*r.extension.extended_to, "extended_to") : json(nullptr);
  doc["extension_cap"] = jsonNumber(r.extension.cap, "extension_cap");
  doc["extension_outcome"] = toString(r.extension.outcome);
  doc["synchronized"] = r.synchronized;
  doc["synchronization"] = toString(r.synchronization);
  doc["spread_band"] = jsonNumber(r.spread_band, "spread_band");
  doc["slowest_time_constant"] =
      r.slowest_time_constant ? jsonNumber(*r.slowest_time_constant, "slowest_time_constant") : json(nullptr);
  doc["final_frequency_spread"] = jsonNumber(r.final_frequency_spread, "final_frequency_spread");
  doc["settling_time"] = jsonNumber(r.settling_time, "settling_time");
  json slip = {{"detected", r.slip.detected},
               {"time", jsonNumber(r.slip.first_time, "phase_slip.time")},
               {"last_time", jsonNumber(r.slip.last_time, "phase_slip.last_time")},
               {"resynchronized", r.slip.resynchronized},
               {"lines", lineIdsJson(network, r.slip.lines)}};
  if (bus_groups) {
    json groups = json::array();
    for (const auto& g : r.slip.groups) groups.push_back(busIdsJson(network, g));
    slip["groups"] = std::move(groups);
  }
  doc["phase_slip"] = std::move(slip);
  doc["delta_omega_com"] = {{"predicted", jsonNumber(r.com.predicted, "delta_omega_com.predicted")},
                            {"simulated", jsonNumber(r.com.simulated, "delta_omega_com.simulated")},
                            {"max_deviation", jsonNumber(r.com.max_deviation, "delta_omega_com.max_deviation")}};
  return doc;
}

bool violated(const Line& line, const LineResult& result) {
  return result.max_abs_flow > line.pmax * (1.0 + kFlowViolationTolerance);
}

json linesJson(const Network& network, const SimulationResult& r) {
  json lines = json::array();
  for (std::size_t l = 0; l < r.lines.size(); ++l) {
    const Line& line = network.line(LineIndex{l});
    const LineResult& lr = r.lines[l];
    lines.push_back({{"id", line.id},
                     {"max_abs_flow", jsonNumber(lr.max_abs_flow, "max_abs_flow")},
                     {"time_of_max", jsonNumber(lr.time_of_max, "time_of_max")},
                     {"pmax", line.pmax},
                     {"limit_at", toString(line.limit_at)},
                     {"violated", violated(line, lr)},
                     {"final_flow", jsonNumber(lr.final_flow, "final_flow")},
                     {"max_abs_flow_from", jsonNumber(lr.max_abs_flow_from, "max_abs_flow_from")},
                     {"max_abs_flow_to", jsonNumber(lr.max_abs_flow_to, "max_abs_flow_to")},
                     {"final_flow_from", jsonNumber(lr.final_flow, "final_flow_from")},
                     {"final_flow_to", jsonNumber(lr.final_flow_to, "final_flow_to")},
                     {"turns", lr.turns}});
  }
  return lines;
}

// Theorem 6.2: a plain droop inverter ends at P_Ref - dw/R; P_F uses the predicted dw_COM.
json busesJson(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
               const SimulationResult& r) {
  const Injections final_inputs = inputsAt(scenario, network.numBuses(), scenario.duration);
  std::vector<bool> is_ced(network.numBuses(), false);
  for (const CedControl& c : control.ced) is_ced[c.bus.value()] = true;
  json buses = json::array();
  for (std::size_t b = 0; b < r.buses.size(); ++b) {
    const Bus& bus = network.bus(BusIndex{b});
    const BusResult& br = r.buses[b];
    json row = {{"id", bus.id},
                {"kind", is_ced[b] ? "ced" : toString(bus.kind)},
                {"final_delta_omega", jsonNumber(br.final_delta_omega, "final_delta_omega")},
                {"final_pg", jsonNumber(br.final_pg, "final_pg")}};
    if (bus.kind == BusKind::Inverter && !is_ced[b]) {
      row["expected_pg"] = jsonNumber(final_inputs.pref[b] - br.final_delta_omega / bus.droop_gain, "expected_pg");
      row["p_f"] = jsonNumber(final_inputs.pref[b] - r.com.predicted / bus.droop_gain, "p_f");
    } else {
      row["expected_pg"] = nullptr;
    }
    buses.push_back(std::move(row));
  }
  return buses;
}

// The CED inverters' duties in this run: γ peak, P_G seen, and whether the steady P_G stays in its rating.
json cedJson(const Network& network, const ControlConfiguration& control,
             const std::vector<OutsideRangeInput>& outside_range, const SimulationResult& r) {
  json ced = json::array();
  for (std::size_t i = 0; i < r.ced.size() && i < control.ced.size(); ++i) {
    const CedResult& c = r.ced[i];
    const Bus& bus = network.bus(c.bus);
    const double final_pg = r.buses.empty() ? 0.0 : r.buses[c.bus.value()].final_pg;
    const double supply_short = std::max(0.0, final_pg - bus.pg_max);
    const double sink_short = std::max(0.0, bus.pg_min - final_pg);
    json row = {{"bus", bus.id},
                {"line", network.line(c.line).id},
                {"gamma_max", jsonNumber(control.ced[i].gamma_max, "gamma_max")},
                {"epsilon", jsonNumber(control.ced[i].epsilon, "epsilon")},
                {"gamma_peak", jsonNumber(c.gamma_peak, "gamma_peak")},
                {"final_pg", jsonNumber(final_pg, "final_pg")},
                {"pg_min_seen", jsonNumber(c.pg_min_seen, "pg_min_seen")},
                {"pg_max_seen", jsonNumber(c.pg_max_seen, "pg_max_seen")},
                {"within_rating", supply_short <= 1e-6 && sink_short <= 1e-6},
                {"transient_within_rating", c.within_rating}};
    if (control.ced[i].law == CedLaw::AllIncident) {  // no gamma_max: the barrier of eq. (51) is unbounded
      row.erase("gamma_max");
      row["law"] = toString(control.ced[i].law);
      row["C"] = jsonNumber(control.ced[i].barrier_c, "C");
    }
    const std::string leaves = "its steady output " + std::to_string(final_pg) + " p.u. leaves [" +
                               std::to_string(bus.pg_min) + ", " + std::to_string(bus.pg_max) + "] by " +
                               std::to_string(std::max(supply_short, sink_short)) + " p.u.";
    if ((supply_short > 1e-6 || sink_short > 1e-6) && !outside_range.empty())
      row["note"] =
          leaves +
          ", driven by inputs outside the declared range (outside_range): no rating is promised there";
    else if (supply_short > 1e-6 || sink_short > 1e-6)
      row["note"] = "under-sized: " + leaves + " (Lemma 6.2 assumes it stays inside)";
    ced.push_back(std::move(row));
  }
  return ced;
}

json integratorJson(const SimulationResult& r) {
  return {{"steps", r.stats.steps},
          {"rhs_evals", r.stats.rhs_evals},
          {"jacobian_evals", r.stats.jacobian_evals},
          {"error_test_failures", r.stats.error_test_failures},
          {"nonlinear_failures", r.stats.nonlinear_failures},
          {"restarts", r.stats.restarts},
          {"jacobian", r.stats.sparse ? "sparse (KLU)" : "dense"}};
}

// A run of a summary report: the head, the most loaded line, the lines beyond pmax, the CED duties
// and the integrator's counts; no per-line, per-bus or series arrays.
json runSummaryJson(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                    const std::vector<OutsideRangeInput>& outside_range, const SimulationResult& r,
                    const std::string& control_label) {
  json doc = runHead(network, scenario, outside_range, r, control_label, false);
  std::optional<std::size_t> worst;
  double worst_loading = 0.0;
  json violated_lines = json::array();
  for (std::size_t l = 0; l < r.lines.size(); ++l) {
    const Line& line = network.line(LineIndex{l});
    const double loading = r.lines[l].max_abs_flow / line.pmax;
    if (!worst || loading > worst_loading) {
      worst = l;
      worst_loading = loading;
    }
    if (violated(line, r.lines[l])) violated_lines.push_back(line.id);
  }
  if (worst) {
    const Line& line = network.line(LineIndex{*worst});
    const LineResult& lr = r.lines[*worst];
    doc["worst_line"] = {{"id", line.id},
                         {"max_abs_flow", jsonNumber(lr.max_abs_flow, "max_abs_flow")},
                         {"time_of_max", jsonNumber(lr.time_of_max, "time_of_max")},
                         {"pmax", line.pmax},
                         {"max_abs_flow_over_pmax", jsonNumber(worst_loading, "max_abs_flow_over_pmax")}};
  } else {
    doc["worst_line"] = nullptr;  // the run has no line results (it failed before its first step)
  }
  doc["violated_lines"] = std::move(violated_lines);
  doc["ced"] = cedJson(network, control, outside_range, r);
  doc["integrator"] = integratorJson(r);
  return doc;
}

// Per scenario of a summary report: what the configuration did there.
const char* scenarioVerdict(const ScenarioVerification& sv) {
  if (!sv.ced_ran) return "not_run";
  if (sv.outsideRange()) return "outside_range";
  return sv.cedHolds() ? "held" : "failed";
}

}  // namespace

json simulationReport(const Network& network, const ControlConfiguration& control, const Scenario& scenario,
                      const SimulationResult& r, const std::string& control_label, bool series) {
  const std::vector<OutsideRangeInput> outside_range = inputsOutsideRange(network, scenario);
  json doc = runHead(network, scenario, outside_range, r, control_label, true);
  doc["lines"] = linesJson(network, r);
  doc["buses"] = busesJson(network, control, scenario, r);
  doc["ced"] = cedJson(network, control, outside_range, r);
  doc["integrator"] = integratorJson(r);
  if (series) doc["series"] = seriesJson(network, control, r.series);
  return doc;
}

json runReport(const Network& network, const DesignOptions& design_options, const MainJob& job, bool series,
               ReportDetail detail) {
  const Verification& v = job.verification;
  const ControlConfiguration& control = job.rating.control;
  const bool summary = detail == ReportDetail::Summary;
  json doc;
  doc["command"] = "run";
  doc["network"] = network.name();
  if (summary) doc["detail"] = toString(detail);  // absent: every scenario in full (also older reports)
  if (job.interrupted) {
    doc["interrupted"] = true;
    doc["stopped_by"] = toString(job.stopped_by);
  }
  doc["verdict"] = verdictJson(summarizeVerdict(network, job));
  doc["design"] = designReport(network, design_options, job.design);
  if (job.configuration_given) {  // run --config: nothing was designed; the given configuration
    doc["configuration_source"] = "given";
    doc["design"]["control"] = controlJson(network, job.rating.control);
  }
  if (job.design.valid && !(job.configuration_given && job.duties.inverters.empty()))
    doc["design"]["rating"] = ratingReport(network, job.duties, assessRating(network, job.duties), job.alternatives,
                                           job.chosen_alternative);
  json configuration = json::array();
  for (std::size_t i = 0; i < control.ced.size(); ++i) {
    const CedControl& c = control.ced[i];
    json entry = c.law == CedLaw::SingleLine
                     ? json{{"bus", network.bus(c.bus).id},
                            {"line", network.line(c.line).id},
                            {"gamma_max", jsonNumber(c.gamma_max, "gamma_max")},
                            {"epsilon", jsonNumber(c.epsilon, "epsilon")}}
                     : json{{"bus", network.bus(c.bus).id},
                            {"law", toString(c.law)},
                            {"epsilon", jsonNumber(c.epsilon, "epsilon")},
                            {"C", jsonNumber(c.barrier_c, "C")}};
    if (i < job.rating.choices.size()) {
      const CedRatingChoice& choice = job.rating.choices[i];
      entry["epsilon_reason"] = choice.reason;
      entry["within_rating"] = choice.within_rating;
      entry["rating_needed"] = {jsonNumber(choice.rating_min, "rating_min"), jsonNumber(choice.rating_max, "rating_max")};
    }
    if (const InverterDuty* bound = job.duties.find(c.bus)) entry["duty_bound"] = dutyBoundJson(network, *bound);
    if (i < job.rating.duties.size()) {
      const CedDuty& duty = job.rating.duties[i];
      entry["duty"] = {{"pg_max_needed", jsonNumber(duty.pg_max_needed, "pg_max_needed")},
                       {"supply_point", duty.supply_point},
                       {"pg_min_needed", jsonNumber(duty.pg_min_needed, "pg_min_needed")},
                       {"sink_point", duty.sink_point},
                       {"points_solved", duty.points_solved}};
    }
    configuration.push_back(std::move(entry));
  }
  doc["configuration"] = std::move(configuration);
  doc["remedies"] = remediesJson(network, job.remedies);
  if (!job.remedies.note.empty()) doc["remedies_note"] = job.remedies.note;
  if (!job.remedies.complete) doc["remedies_complete"] = false;
  json line_loading = json::array();
  for (const LineLoading& row : v.line_loading) {
    const auto name = [&](const std::optional<std::size_t>& i) -> json {
      if (!i) return nullptr;
      return v.scenarios[*i].scenario.name;
    };
    line_loading.push_back({{"line", network.line(row.line).id},
                            {"ced_max_loading", row.ced_scenario ? jsonNumber(row.ced_max_loading, "ced_max_loading")
                                                                 : json(nullptr)},
                            {"ced_scenario", name(row.ced_scenario)},
                            {"droop_max_loading", jsonNumber(row.droop_max_loading, "droop_max_loading")},
                            {"droop_scenario", name(row.droop_scenario)}});
  }
  doc["line_loading"] = std::move(line_loading);
  json droop_duty = json::array();
  for (const InverterDuty& d : job.duties.inverters)
    if (!d.ced_line) droop_duty.push_back(dutyBoundJson(network, d));
  doc["droop_duty"] = std::move(droop_duty);
  json rating_problems = json::array();
  for (const std::string& p : job.rating.problems) rating_problems.push_back(p);
  doc["rating_problems"] = std::move(rating_problems);
  doc["generated_duration"] = jsonNumber(v.generated_duration, "generated_duration");
  doc["extended_runs"] = v.extended_runs;
  json problems = json::array();
  for (const std::string& p : v.problems) problems.push_back(p);
  doc["problems"] = std::move(problems);
  doc["topology"] = topologyJson(network);
  json scenarios = json::array();
  const std::vector<std::vector<FullDetailReason>> full_because =
      summary ? fullDetailReasons(network, job) : std::vector<std::vector<FullDetailReason>>();
  for (std::size_t i = 0; i < v.scenarios.size(); ++i) {
    const ScenarioVerification& sv = v.scenarios[i];
    json p = {{"equilibrium_excluded", sv.prediction.equilibrium_excluded},
              {"loadability", jsonNumber(sv.prediction.loadability, "loadability")},
              {"at", sv.prediction.at},
              {"exact", sv.prediction.exact}};
    if (sv.prediction.critical_cut)
      p["critical_cut"] = {{"buses", busIdsJson(network, sv.prediction.critical_cut->buses)},
                           {"lines", lineIdsJson(network, sv.prediction.critical_cut->lines)},
                           {"imbalance", jsonNumber(sv.prediction.critical_cut->imbalance, "imbalance")},
                           {"capacity", jsonNumber(sv.prediction.critical_cut->capacity, "capacity")}};
    const bool consistent = !sv.prediction.equilibrium_excluded || !sv.droop.synchronized;
    p["droop_outcome_consistent"] = sv.prediction.exact ? (sv.prediction.equilibrium_excluded != sv.droop.synchronized)
                                                        : consistent;
    json entry = {{"name", sv.scenario.name}, {"origin", toString(sv.origin)}};
    const bool full = !summary || !full_because[i].empty();
    if (summary) {
      entry["detail"] = toString(full ? ReportDetail::Full : ReportDetail::Summary);
      if (full) {
        json why = json::array();
        for (const FullDetailReason r : full_because[i]) why.push_back(toString(r));
        entry["full_because"] = std::move(why);
      }
      entry["verdict"] = scenarioVerdict(sv);
    }
    markOutsideRange(entry, network, sv.outside_range);
    entry["theorem_3_1"] = std::move(p);
    // A droop-only audit (no valid design) has no CED run: null, not an empty run.
    if (full) {
      entry["ced"] = sv.ced_ran ? simulationReport(network, control, sv.scenario, sv.ced, "ced", series) : json(nullptr);
      entry["droop"] = simulationReport(network, ControlConfiguration{}, sv.scenario, sv.droop, "droop", series);
    } else {
      const std::vector<OutsideRangeInput> outside_range = inputsOutsideRange(network, sv.scenario);
      entry["ced"] = sv.ced_ran ? runSummaryJson(network, control, sv.scenario, outside_range, sv.ced, "ced")
                                : json(nullptr);
      entry["droop"] =
          runSummaryJson(network, ControlConfiguration{}, sv.scenario, outside_range, sv.droop, "droop");
    }
    scenarios.push_back(std::move(entry));
  }
  doc["scenarios"] = std::move(scenarios);
  return doc;
}

std::string lineLoadingCsv(const Network& network, const Verification& verification) {
  const auto field = [](const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  const auto number = [](double x) { return nlohmann::json(x).dump(); };  // shortest round trip
  const auto scenario = [&](const std::optional<std::size_t>& i) {
    return i ? field(verification.scenarios[*i].scenario.name) : std::string();
  };
  std::string out = "line,ced_max_loading,ced_scenario,droop_max_loading,droop_scenario\r\n";
  for (const LineLoading& row : verification.line_loading)
    out += field(network.line(row.line).id) + "," + (row.ced_scenario ? number(row.ced_max_loading) : std::string()) + "," +
           scenario(row.ced_scenario) +
           "," + number(row.droop_max_loading) + "," + scenario(row.droop_scenario) + "\r\n";
  return out;
}

std::string runSummaryText(const Network& network, const MainJob& job) {
  std::ostringstream out;
  out.precision(4);
  out << "cedplan run: " << network.name() << "\n";
  const Design& d = job.design;
  if (job.configuration_given)
    out << "  configuration: given (--config), not designed; enforced lines {" << joinLineIds(network, d.key.lines())
        << "}\n";
  else
    out << "  design: " << (d.valid ? "valid" : "no valid configuration") << ", key lines {"
      << joinLineIds(network, d.key.lines()) << "}\n";
  for (std::size_t i = 0; i < job.rating.control.ced.size() && i < kListedLines; ++i) {
    const CedControl& c = job.rating.control.ced[i];
    if (c.law == CedLaw::AllIncident)
      out << "    CED inverter at bus " << network.bus(c.bus).id << " on every incident line (eq. 51): epsilon "
          << c.epsilon << ", C " << c.barrier_c << "\n";
    else
      out << "    CED inverter at bus " << network.bus(c.bus).id << " on line " << network.line(c.line).id
          << ": gamma_max " << c.gamma_max << ", epsilon " << c.epsilon << "\n";
  }
  if (job.rating.control.ced.size() > kListedLines)
    out << "    ... and " << job.rating.control.ced.size() - kListedLines << " more CED inverters (see the JSON)\n";
  const Verification& v = job.verification;
  const VerdictSummary verdict = summarizeVerdict(network, job);
  std::size_t file = 0, stress = 0, samples = 0;
  for (const ScenarioVerification& sv : v.scenarios)
    (sv.origin == ScenarioOrigin::File ? file : sv.origin == ScenarioOrigin::Stress ? stress : samples) += 1;
  out << "  verified " << v.scenarios.size() << " scenarios (" << file << " from the file, " << stress << " stress, "
      << samples << " samples): " << heldSentence(verdict) << "\n";
  out << "  " << droopSentence(verdict);
  if (network.isRadial() && network.isLossless())
    out << "; Theorem 3.1 (exact on this radial network) disagreed in " << v.prediction_mismatches;
  else if (network.isRadial())
    out << "; Theorem 3.1 (exact only without losses: this network has lines with G > 0) disagreed in "
        << v.prediction_mismatches;
  out << "\n  " << ratingSentence(verdict);
  if (!verdict.lossy_note.empty()) out << "\n  lossy lines: " << verdict.lossy_note;
  if (v.extended_runs > 0)
    out << "\n  " << v.extended_runs
        << (v.extended_runs == 1 ? " run was still settling at the end of its scenario"
                                 : " runs were still settling at the end of their scenario")
        << " and went on from there (at most to max("
        << simulation_tolerance::kExtensionCapFactor << " x duration, duration + "
        << simulation_tolerance::kExtensionCapAllowance << " s))";
  out << "\n";
  if (v.outside_range > 0) out << "  " << outsideRangeNote(v) << "\n";
  out << "  verdict: " << toString(job.verdict) << "\n";
  const std::vector<std::string>& reasons = verdict.reasons;
  for (std::size_t i = 0; i < reasons.size() && i < 5; ++i) out << "    - " << reasons[i] << "\n";
  if (reasons.size() > 5) out << "    - ... and " << reasons.size() - 5 << " more in the report\n";
  const std::vector<std::string> remedies = remedyLines(remediesJson(network, job.remedies));
  if (!remedies.empty()) out << "  what to change (remedies of one number go together):\n";
  for (std::size_t i = 0; i < remedies.size() && i < 8; ++i) out << "    " << remedies[i] << "\n";
  if (remedies.size() > 8) out << "    ... and " << remedies.size() - 8 << " more in the report\n";
  if (remedies.empty() && !job.remedies.note.empty()) out << "  remedies: " << job.remedies.note << "\n";
  return out.str();
}

}  // namespace cedplan
