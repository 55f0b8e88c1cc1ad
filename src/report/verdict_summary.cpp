#include "cedplan/report/verdict_summary.hpp"

#include <algorithm>
#include <cmath>

#include "cedplan/report/json_report.hpp"
#include "cedplan/report/outcome_text.hpp"

namespace cedplan {

using json = nlohmann::ordered_json;

namespace {

std::optional<WorstLoading> worstLoading(const Network& network, const Verification& v,
                                         double LineLoading::*loading, std::optional<std::size_t> LineLoading::*at) {
  std::optional<WorstLoading> worst;
  for (const LineLoading& row : v.line_loading) {
    if (!(row.*at) || *(row.*at) >= v.scenarios.size()) continue;
    if (!worst || row.*loading > worst->ratio)
      worst = WorstLoading{network.line(row.line).id, v.scenarios[*(row.*at)].scenario.name, row.*loading};
  }
  return worst;
}

json loadingJson(const std::optional<WorstLoading>& w) {
  if (!w) return nullptr;
  return {{"line", w->line}, {"scenario", w->scenario}, {"max_abs_flow_over_pmax", jsonNumber(w->ratio, "loading")}};
}

std::optional<WorstLoading> loadingFrom(const json& j) {
  if (!j.is_object() || !j.contains("line") || !j["line"].is_string() || j["line"].get<std::string>().empty())
    return std::nullopt;
  WorstLoading w;
  w.line = j["line"].get<std::string>();
  w.scenario = j.value("scenario", std::string());
  if (j.contains("max_abs_flow_over_pmax") && j["max_abs_flow_over_pmax"].is_number())
    w.ratio = j["max_abs_flow_over_pmax"].get<double>();
  return w;
}

std::size_t count(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number_unsigned() ? j[key].get<std::size_t>() : 0;
}
double real(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

std::string range(double lo, double hi) { return "[" + fixed4(lo) + ", " + fixed4(hi) + "]"; }

}  // namespace

std::vector<RatingNeed> ratingNeeds(const Network& network, const DutyBounds& duties) {
  std::vector<RatingNeed> out;
  for (const InverterDuty& d : duties.inverters) {
    const Bus& bus = network.bus(d.bus);
    if (d.supplyExcess(bus) + d.sinkExcess(bus) <= kDutyBoundSlack) continue;
    out.push_back({bus.id, d.ced_line.has_value(), bus.pg_min, bus.pg_max, d.sink.bound, d.supply.bound,
                   d.sink.proven && d.supply.proven});
  }
  return out;
}

VerdictSummary summarizeVerdict(const Network& network, const MainJob& job) {
  const Verification& v = job.verification;
  VerdictSummary s;
  s.status = job.verdict;
  s.control = v.droop_only || !job.design.valid ? VerifiedControl::DroopOnly : VerifiedControl::Ced;
  s.design_valid = job.design.valid;
  s.ced_inverters = s.control == VerifiedControl::Ced ? job.rating.control.ced.size() : 0;
  s.scenarios = v.scenarios.size();
  if (job.interrupted) s.scenarios_planned = v.planned;
  s.ced_failures = s.control == VerifiedControl::Ced ? v.ced_failures : 0;
  s.outside_range = v.outside_range;
  s.outside_range_note = outsideRangeNote(v);
  if (!network.isLossless()) s.lossy_note = lossyRunNote();
  s.ced_held = s.control == VerifiedControl::Ced ? s.scenarios - std::min(s.scenarios, s.outside_range + s.ced_failures) : 0;
  s.rating_failures = v.rating_failures;
  s.droop_overloads = v.droop_overloads;
  s.droop_losses = v.droop_losses;
  s.droop_inconclusive = v.droop_inconclusive;
  s.theorem_3_1_mismatches = v.prediction_mismatches;
  // run --config with an all-incident-line inverter: no duty bound was computed.
  const bool bounded = job.design.valid && !(job.configuration_given && job.duties.inverters.empty());
  s.rating_status = bounded ? assessRating(network, job.duties).status : RatingStatus::NotBounded;
  s.rating_excess = job.rating_excess;
  s.rating_needed = ratingNeeds(network, job.duties);
  if (s.control == VerifiedControl::Ced)
    s.worst_ced_loading = worstLoading(network, v, &LineLoading::ced_max_loading, &LineLoading::ced_scenario);
  s.worst_droop_loading = worstLoading(network, v, &LineLoading::droop_max_loading, &LineLoading::droop_scenario);
  s.reasons = verdictReasons(network, job);
  return s;
}

json verdictJson(const VerdictSummary& s) {
  json reasons = json::array();
  for (const std::string& r : s.reasons) reasons.push_back(r);
  json needs = json::array();
  for (const RatingNeed& n : s.rating_needed)
    needs.push_back({{"bus", n.bus},
                     {"control", n.ced ? "ced" : "droop"},
                     {"pg_min", jsonNumber(n.pg_min, "pg_min")},
                     {"pg_max", jsonNumber(n.pg_max, "pg_max")},
                     {"duty_min", jsonNumber(n.duty_min, "duty_min")},
                     {"duty_max", jsonNumber(n.duty_max, "duty_max")},
                     {"proven", n.proven}});
  json out = {{"status", toString(s.status)},
              {"valid", s.status == Verdict::Valid},
              {"control", toString(s.control)},
              {"design_valid", s.design_valid},
              {"ced_inverters", s.ced_inverters},
              {"reasons", std::move(reasons)},
              {"scenarios", s.scenarios},
              {"scenarios_held", s.ced_held},
              {"ced_failures", s.ced_failures},
              {"rating_failures", s.rating_failures},
              {"droop_losses", s.droop_losses},
              {"droop_inconclusive", s.droop_inconclusive},
              {"droop_overloads", s.droop_overloads},
              {"rating_status", toString(s.rating_status)},
              {"rating_excess", jsonNumber(s.rating_excess, "rating_excess")},
              {"rating_needed", std::move(needs)},
              {"theorem_3_1_mismatches", s.theorem_3_1_mismatches},
              {"worst_line_loading", loadingJson(s.worst_ced_loading)},
              {"worst_droop_line_loading", loadingJson(s.worst_droop_loading)}};
  if (s.scenarios_planned) out["scenarios_planned"] = *s.scenarios_planned;
  out["outside_range"] = s.outside_range;
  if (!s.outside_range_note.empty()) out["outside_range_note"] = s.outside_range_note;
  if (!s.lossy_note.empty()) out["lossy_note"] = s.lossy_note;
  return out;
}

std::string lossyRunNote() {
  return "some lines have a conductance G > 0: the guarantees of Theorems 3.1, 5.1 and 6.1 (and Lemma 6.2's "
         "invariance) are for the lossless model and do not formally apply; these results are simulation evidence "
         "on the lossy model, with each line's flow measured at both ends and pmax judged at the end(s) its "
         "limit_at names (default both)";
}

VerdictSummary verdictFromJson(const json& j) {
  VerdictSummary s;
  if (!j.is_object()) return s;
  s.status = parseEnum<Verdict>(j.value("status", std::string())).value_or(Verdict::Invalid);
  s.control = parseEnum<VerifiedControl>(j.value("control", std::string())).value_or(VerifiedControl::Ced);
  s.design_valid = j.contains("design_valid") && j["design_valid"].is_boolean() && j["design_valid"].get<bool>();
  s.ced_inverters = count(j, "ced_inverters");
  s.scenarios = count(j, "scenarios");
  if (j.contains("scenarios_planned")) s.scenarios_planned = count(j, "scenarios_planned");
  s.ced_failures = count(j, "ced_failures");
  s.ced_held = j.contains("scenarios_held") ? count(j, "scenarios_held") : s.scenarios - std::min(s.scenarios, s.ced_failures);
  // (older reports have no outside_range: every scenario was judged)
  s.rating_failures = count(j, "rating_failures");
  s.droop_losses = count(j, "droop_losses");
  s.droop_inconclusive = count(j, "droop_inconclusive");
  if (j.contains("lossy_note") && j["lossy_note"].is_string()) s.lossy_note = j["lossy_note"].get<std::string>();
  s.droop_overloads = count(j, "droop_overloads");
  s.theorem_3_1_mismatches = count(j, "theorem_3_1_mismatches");
  s.outside_range = count(j, "outside_range");
  s.outside_range_note = j.value("outside_range_note", std::string());
  s.rating_status = parseEnum<RatingStatus>(j.value("rating_status", std::string())).value_or(RatingStatus::NotBounded);
  s.rating_excess = real(j, "rating_excess");
  if (j.contains("rating_needed") && j["rating_needed"].is_array())
    for (const json& n : j["rating_needed"]) {
      if (!n.is_object()) continue;
      s.rating_needed.push_back({n.value("bus", std::string()), n.value("control", std::string()) == "ced",
                                 real(n, "pg_min"), real(n, "pg_max"), real(n, "duty_min"), real(n, "duty_max"),
                                 n.contains("proven") && n["proven"].is_boolean() && n["proven"].get<bool>()});
    }
  if (j.contains("worst_line_loading")) s.worst_ced_loading = loadingFrom(j["worst_line_loading"]);
  if (j.contains("worst_droop_line_loading")) s.worst_droop_loading = loadingFrom(j["worst_droop_line_loading"]);
  if (j.contains("reasons") && j["reasons"].is_array())
    for (const json& r : j["reasons"])
      if (r.is_string()) s.reasons.push_back(r.get<std::string>());
  return s;
}

std::string heldSentence(const VerdictSummary& s) {
  const std::string of = std::to_string(s.scenarios) + " scenarios";
  if (s.control == VerifiedControl::DroopOnly)
    return "no valid design, so no configuration was verified: plain droop alone was audited over " + of;
  std::string out = s.ced_inverters == 0
                        ? "the configuration (plain droop everywhere: no key line is needed) held "
                        : "the CED configuration (" + std::to_string(s.ced_inverters) + " CED inverters) held ";
  out += std::to_string(s.ced_held) + " of " +
         (s.outside_range > 0 ? "the " + std::to_string(s.scenarios - s.outside_range) + " scenarios inside the range" : of);
  if (s.worst_ced_loading)
    out += ", max |P|/pmax = " + fixed4(s.worst_ced_loading->ratio) + " on " + s.worst_ced_loading->line + " in '" +
           s.worst_ced_loading->scenario + "'";
  return out;
}

std::string droopSentence(const VerdictSummary& s) {
  std::string out = "plain droop overloaded a line in " + std::to_string(s.droop_overloads) + " of them and lost "
                    "synchronization in " + std::to_string(s.droop_losses);
  if (s.droop_inconclusive > 0) out += " (" + std::to_string(s.droop_inconclusive) + " more had not settled by their end)";
  if (s.worst_droop_loading)
    out += ", max |P|/pmax = " + fixed4(s.worst_droop_loading->ratio) + " on " + s.worst_droop_loading->line + " in '" +
           s.worst_droop_loading->scenario + "'";
  return out;
}

std::string ratingText(RatingStatus status, double excess, const std::vector<RatingNeed>& needs, bool design_valid) {
  switch (status) {
    case RatingStatus::NotBounded:
      return design_valid ? "rating: the worst-case duty bound is not known"
                          : "rating: not bounded (there is no valid configuration to bound)";
    case RatingStatus::WithinRating:
      return "rating: every inverter stays within its rating over the whole range (worst-case duty bound)";
    case RatingStatus::NeedsLargerCedRating:
    case RatingStatus::DroopOutOfRange: break;
  }
  std::string out = "rating: worst-case duties leave the ratings by " + fixed4(excess) + " p.u. in total";
  for (const RatingNeed& n : needs)
    out += std::string("; ") + (n.ced ? "CED" : "droop") + " inverter at bus " + n.bus + (n.proven ? " needs " : " may need ") +
           range(std::min(n.pg_min, n.duty_min), std::max(n.pg_max, n.duty_max)) + " (rated " + range(n.pg_min, n.pg_max) + ")";
  return out;
}

std::string ratingSentence(const VerdictSummary& s) {
  return ratingText(s.rating_status, s.rating_excess, s.rating_needed, s.design_valid);
}

std::string ratedDesignSummary(const Network& network, const RatedDesign& rated) {
  const Design& d = rated.design;
  std::string out = std::string(d.valid ? "valid design" : "no valid configuration") + ", key lines {" +
                    joinLineIds(network, d.key.lines()) + "}, " + std::to_string(rated.control.ced.size()) +
                    " CED inverters";
  if (!rated.control.ced.empty()) out += " (epsilon " + significant(rated.control.ced.front().epsilon) + ")";
  return out + "; " + ratingText(rated.rating.status, rated.rating.rating_excess, ratingNeeds(network, rated.duties),
                                 d.valid);
}

}  // namespace cedplan
