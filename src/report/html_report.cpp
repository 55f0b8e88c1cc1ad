#include "cedplan/report/html_report.hpp"

#include <algorithm>
#include <cmath>

#include "cedplan/analysis/design.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/network_diagram.hpp"
#include "cedplan/report/outcome_text.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "cedplan/report/svg_writer.hpp"
#include "cedplan/report/verdict_summary.hpp"
#include "html_diagram_input.hpp"
#include "html_json_access.hpp"
#include "html_scenario_plots.hpp"
#include "html_style.hpp"

namespace cedplan {

namespace {

using html::flag;
using html::Json;
using html::member;
using html::number;
using html::strings;
using html::text;

constexpr std::size_t kReasonsShown = 8;  // the rest behind a <details>
// Tables of more rows (a line or a scenario each, on large networks): the rows that matter most
// shown, the rest behind a <details>, so that the page stays readable at hundreds of lines.
constexpr std::size_t kTableRowsShown = 30;

std::string esc(const std::string& s) { return escapeXml(s); }
// 4 significant digits, and round-off (|x| < 1e-9) shown as 0.
std::string num(double v, int significant = 4) {
  return formatSignificant(std::fabs(v) < 1e-9 ? 0.0 : v, significant);
}
std::string td(const std::string& html_text) { return "<td>" + html_text + "</td>"; }
std::string tdNum(double v) { return "<td class=\"num\">" + num(v) + "</td>"; }
std::string okCell(bool ok) { return ok ? "<td class=\"ok\">OK</td>" : "<td class=\"bad\">not OK</td>"; }
std::string yesNoCell(bool yes, bool good_when_yes) {
  return std::string("<td class=\"") + (yes == good_when_yes ? "ok" : "bad") + "\">" + (yes ? "yes" : "no") + "</td>";
}
std::string joined(const std::vector<std::string>& items, const std::string& empty = "none") {
  if (items.empty()) return empty;
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}
std::string setText(const std::vector<std::string>& items) { return "{" + joined(items, "") + "}"; }
std::string range(double lo, double hi) { return "[" + num(lo) + ", " + num(hi) + "]"; }

// `header` (its <tr>) and `rows` (one <tr> each) as a table. Above kTableRowsShown rows, the
// kTableRowsShown of largest `score` are shown (in their order) and the others follow in a
// collapsed <details> with the same header; `what` names the rows ("lines", "scenarios").
std::string collapsedTable(const std::string& header, const std::vector<std::string>& rows,
                           const std::vector<double>& score, const std::string& what) {
  std::string out = "<table>\n" + header;
  if (rows.size() <= kTableRowsShown) {
    for (const std::string& r : rows) out += r;
    return out + "</table>\n";
  }
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  std::vector<char> shown(rows.size(), 0);
  for (std::size_t k = 0; k < kTableRowsShown; ++k) shown[order[k]] = 1;
  std::string rest;
  for (std::size_t i = 0; i < rows.size(); ++i) (shown[i] ? out : rest) += rows[i];
  return out + "</table>\n<details class=\"more-rows\"><summary>" + std::to_string(rows.size() - kTableRowsShown) +
         " more " + what + "</summary>\n<table>\n" + header + rest + "</table>\n</details>\n";
}

std::string verdictExplanation(const std::string& status) {
  switch (parseEnum<Verdict>(status).value_or(Verdict::Invalid)) {
    case Verdict::Valid:
      return "Every scenario held under the CED configuration (synchronized, every line within pmax) and every CED "
             "inverter stayed within its rating.";
    case Verdict::NeedsLargerCedRating:
      return "Every scenario held under the CED configuration, but a CED inverter must be rated larger than the "
             "network file says (see “rating needed”).";
    case Verdict::Interrupted:
      return "The run was stopped before every scenario was verified: the verdict is not known; the figures cover "
             "the scenarios finished.";
    case Verdict::Invalid: break;
  }
  return "The configuration is not valid: no deployable design exists, or some scenario failed under CED (reasons "
         "below).";
}

std::string cedSummary(const Json& report, const NetworkDiagramSpec& diagram) {
  std::string out;
  for (const Json& c : member(report, "configuration")) {
    const std::string bus = text(c, "bus"), line = text(c, "line");
    if (!out.empty()) out += "<br>";
    if (text(c, "law") == "all_incident") {  // run --config: Chapter 4's law, no line, no gamma_max
      out += "bus " + esc(bus) + " on every incident line (eq. (51)): ε " + num(number(c, "epsilon")) + ", C " +
             num(number(c, "C"));
      continue;
    }
    out += "bus " + esc(bus) + " on line " + esc(line) + " (σ = " + esc(html::otherEnd(diagram, line, bus)) +
           "): γMax " + num(number(c, "gamma_max")) + ", ε " + num(number(c, "epsilon"));
    for (const Json& d : member(member(report, "design"), "ced"))
      if (text(d, "bus") == bus && text(d, "line") == line)
        out += ", τMax " + num(number(d, "tau_max")) + ", τMin " + num(number(d, "tau_min")) + " rad/s (" +
               esc(text(d, "placement")) + ")";
  }
  return out.empty() ? "none" : out;
}

// The rating row: what the worst-case duty bound says, from the verdict itself.
std::string ratingRow(const VerdictSummary& verdict) {
  const bool within = verdict.rating_status == RatingStatus::WithinRating;
  if (within || verdict.rating_status == RatingStatus::NotBounded) return esc(ratingSentence(verdict));
  return "<span class=\"warn\">" + esc(ratingSentence(verdict)) + "</span>";
}

std::string verdictBox(const Json& report, const NetworkDiagramSpec& diagram) {
  const VerdictSummary verdict = verdictFromJson(member(report, "verdict"));
  const Json& design = member(report, "design");
  std::string status = toString(verdict.status);
  if (flag(report, "interrupted")) status = "interrupted";
  // The figures as data attributes: the same values the JSON verdict holds (checked by the tests).
  std::string out = "<section id=\"verdict\" class=\"verdict " + esc(status) + "\" data-verdict=\"" + esc(status) +
                    "\" data-control=\"" + esc(toString(verdict.control)) + "\" data-scenarios=\"" +
                    std::to_string(verdict.scenarios) + "\" data-held=\"" + std::to_string(verdict.ced_held) +
                    "\" data-droop-overloads=\"" + std::to_string(verdict.droop_overloads) +
                    "\" data-droop-losses=\"" + std::to_string(verdict.droop_losses) + "\" data-rating-status=\"" +
                    esc(toString(verdict.rating_status)) + "\" data-rating-excess=\"" + num(verdict.rating_excess, 12) +
                    "\">\n<div class=\"status\">Verdict: " + esc(status) + "</div>\n<p class=\"why\">" +
                    esc(verdictExplanation(status)) + "</p>\n<table>\n";
  const auto row = [&](const std::string& what, const std::string& value) {
    out += "<tr><th>" + what + "</th><td>" + value + "</td></tr>\n";
  };
  row("design", flag(design, "valid") ? "<span class=\"ok\">valid</span> (method " + esc(text(design, "method")) + ")"
                                      : "<span class=\"bad\">no valid configuration</span>: " + esc(text(design, "reason")));
  const std::vector<std::string> key = strings(member(design, "key_lines"));
  row("key lines", key.empty()              ? "none: plain droop already keeps every line within pmax over the range"
                   : flag(design, "valid") ? esc(setText(key))
                                           : esc(setText(key)) + " (the smallest satisficing set; not deployable)");
  row("CED inverters", cedSummary(report, diagram));
  const bool held_all = verdict.ced_held + verdict.outside_range == verdict.scenarios;
  row(verdict.control == VerifiedControl::DroopOnly ? "verified"
      : verdict.ced_inverters == 0                  ? "scenarios held (plain droop everywhere)"
                                                    : "scenarios held under CED",
      verdict.control == VerifiedControl::DroopOnly
          ? esc(heldSentence(verdict))
          : (held_all ? "<span class=\"ok\">" : "<span class=\"bad\">") + std::to_string(verdict.ced_held) + " of " +
                std::to_string(verdict.scenarios - verdict.outside_range) + "</span>" +
                (verdict.worst_ced_loading ? ", max |P|/pmax = " + num(verdict.worst_ced_loading->ratio) + " on " +
                                                 esc(verdict.worst_ced_loading->line) + " in scenario " +
                                                 esc(verdict.worst_ced_loading->scenario)
                                           : std::string()));
  if (verdict.outside_range > 0)
    row("scenarios outside the declared range", "<span class=\"warn\">" + std::to_string(verdict.outside_range) +
                                                    "</span>: " + esc(verdict.outside_range_note));
  row("plain droop", esc(droopSentence(verdict)));
  if (!verdict.lossy_note.empty())
    row("lossy lines", "<span class=\"warn\">simulation evidence, not a guarantee</span>: " + esc(verdict.lossy_note));
  row("rating (worst case over the range)", ratingRow(verdict));
  row("Theorem 3.1 vs plain droop", std::to_string(verdict.theorem_3_1_mismatches) + " disagreements");
  out += "</table>\n";
  // What to change: the same lines as the summary's (json_report.hpp remedyLines).
  const std::vector<std::string> remedies = remedyLines(member(report, "remedies"));
  if (!remedies.empty()) {
    out += "<h4>What to change (remedies of one number go together)</h4>\n<ul class=\"remedies\">\n";
    for (const std::string& r : remedies) out += "<li>" + esc(r) + "</li>\n";
    out += "</ul>\n";
  } else if (!text(report, "remedies_note").empty()) {
    out += "<p class=\"note\">Remedies: " + esc(text(report, "remedies_note")) + "</p>\n";
  }
  const std::vector<std::string>& reasons = verdict.reasons;
  if (!reasons.empty()) {
    out += "<h4>Why</h4>\n<ul>\n";
    for (std::size_t i = 0; i < reasons.size() && i < kReasonsShown; ++i) out += "<li>" + esc(reasons[i]) + "</li>\n";
    out += "</ul>\n";
    if (reasons.size() > kReasonsShown) {
      out += "<details><summary>" + std::to_string(reasons.size() - kReasonsShown) + " more reasons</summary><ul>\n";
      for (std::size_t i = kReasonsShown; i < reasons.size(); ++i) out += "<li>" + esc(reasons[i]) + "</li>\n";
      out += "</ul></details>\n";
    }
  }
  return out + "</section>\n";
}

std::string diagramSection(const NetworkDiagramSpec& diagram) {
  return "<section id=\"network\">\n<h2>Network</h2>\n<figure class=\"diagram\">" + networkDiagramSvg(diagram) +
         "</figure>\n<p class=\"sub\">Each line is labelled with its id, pmax and the flow bounds [lb, ub] of the "
         "design's key line set (p.u.; above 16 lines only key lines and lines beyond pmax are labelled, every line "
         "shows its figures on hover); key lines are orange, lines whose bounds exceed pmax red. CED inverters have "
         "an orange ring and name σ, the bus at the other end of the line they enforce. Critical cuts of Theorem 3.1 "
         "are drawn in the scenario sections below.</p>\n</section>\n";
}

std::string boundMethodTitle(const std::string& method) {
  switch (parseEnum<BoundMethod>(method).value_or(BoundMethod::Faithful)) {
    case BoundMethod::Lp: return "LP relaxation";
    case BoundMethod::Kvl: return "LP relaxation with the angle law";
    default: return "Procedure 5.1, " + method;
  }
}

std::string boundsTable(const Json& design) {
  const Json& bounds = member(design, "bounds");
  if (!bounds.is_array() || bounds.empty()) return "<p class=\"note\">No bounds in this report.</p>\n";
  const bool four = member(bounds[0], "ub_sourcing").is_number() || member(bounds[0], "ub_sourcing").is_string();
  const std::string method = text(design, "method");
  std::string out = "<h3>Bounds on line flows (" + esc(boundMethodTitle(method)) + ") for key lines " +
                    esc(setText(strings(member(design, "key_lines")))) + "</h3>\n";
  std::string header = "<tr><th>line</th><th>from</th><th>to</th><th>key</th>";
  if (four) header += "<th>ub sourcing</th><th>ub sinking</th><th>lb sourcing</th><th>lb sinking</th>";
  header += "<th>lb (p.u.)</th><th>ub (p.u.)</th><th>pmax (p.u.)</th><th>within ±pmax</th></tr>\n";
  std::vector<std::string> rows;
  std::vector<double> score;  // key lines and lines beyond pmax first, then by bound over pmax
  for (const Json& b : bounds) {
    std::string row = "<tr>" + td(esc(text(b, "id"))) + td(esc(text(b, "from"))) + td(esc(text(b, "to"))) +
                      td(flag(b, "key") ? "<b>key</b>" : "");
    if (four)
      row += tdNum(number(b, "ub_sourcing")) + tdNum(number(b, "ub_sinking")) + tdNum(number(b, "lb_sourcing")) +
             tdNum(number(b, "lb_sinking"));
    row += tdNum(number(b, "lb")) + tdNum(number(b, "ub")) + tdNum(number(b, "pmax")) + okCell(flag(b, "ok")) + "</tr>\n";
    rows.push_back(std::move(row));
    const double reach = std::max(std::fabs(number(b, "lb")), std::fabs(number(b, "ub"))) / number(b, "pmax");
    score.push_back((flag(b, "key") || !flag(b, "ok") ? 1e300 : 0.0) + (std::isfinite(reach) ? reach : 1e300));
  }
  out += collapsedTable(header, rows, score, "lines");
  if (!text(design, "bounds_message").empty()) out += "<p class=\"note\">" + esc(text(design, "bounds_message")) + "</p>\n";
  return out;
}

std::string checksTable(const Json& design) {
  std::string out = "<h3>Checks</h3>\n<table>\n<tr><th>check</th><th>result</th><th>detail</th></tr>\n";
  for (const Json& c : member(design, "checks"))
    out += "<tr>" + td(esc(text(c, "name"))) + okCell(flag(c, "pass")) + td(esc(text(c, "detail"))) + "</tr>\n";
  return out + "</table>\n";
}

// "the work budget" for "work_budget" (the words of outcome_text.hpp), the name itself otherwise.
std::string stoppedByText(const std::string& name) {
  const std::optional<SearchStop> stop = parseEnum<SearchStop>(name);
  return stop ? stopText(*stop, SearchOptions{}) : name;
}

std::string searchSection(const Json& design) {
  std::string out = "<h3>Key line search</h3>\n";
  const Json& s = member(design, "search");
  if (!s.is_object())
    return out + "<p>Key lines " + esc(parseEnum<KeySource>(text(design, "key_source")) == KeySource::Given ? "given with --key" : "as reported") +
           ": " + esc(setText(strings(member(design, "key_lines")))) + ".</p>\n";
  std::string minimal;
  for (const Json& set : member(s, "minimal")) minimal += (minimal.empty() ? "" : " ") + setText(strings(set));
  out += "<table>\n<tr><th>mode</th><td>" + esc(text(s, "mode")) + "</td></tr>\n<tr><th>proven</th><td>" +
         (flag(s, "proven") ? "yes" : "no") + "</td></tr>\n<tr><th>complete</th><td>" +
         (flag(s, "complete") ? "yes" : "no (stopped by " + esc(stoppedByText(text(s, "stopped_by"))) + ")") +
         "</td></tr>\n<tr><th>key sets tested</th><td>" +
         num(number(s, "tested"), 12) + "</td></tr>\n<tr><th>satisficing sets found</th><td>" +
         num(number(s, "satisficing_count"), 12) + "</td></tr>\n<tr><th>minimal sets</th><td>" +
         esc(minimal.empty() ? std::string("none") : minimal) + "</td></tr>\n</table>\n";
  if (!text(s, "note").empty()) out += "<p class=\"sub\">" + esc(text(s, "note")) + "</p>\n";
  return out;
}

std::string configurationSection(const Json& report, const NetworkDiagramSpec& diagram) {
  const Json& design = member(report, "design");
  std::string out = "<h3>Configuration: CED inverters, τ and γMax (Lemma 6.1, eq. 157), ε for the rating</h3>\n";
  const Json& configuration = member(report, "configuration");
  if (!configuration.is_array() || configuration.empty())
    return out + "<p>No CED inverter: every inverter keeps plain droop (buses " +
           esc(joined(strings(member(design, "droop_buses")))) + ").</p>\n";
  out += "<table>\n<tr><th>CED bus</th><th>line</th><th>σ</th><th>placement</th><th>τMax (rad/s)</th>"
         "<th>τMin (rad/s)</th><th>γMax required</th><th>γMax</th><th>ε</th><th>within rating</th>"
         "<th>rating needed (p.u.)</th></tr>\n";
  std::string reasons;
  for (const Json& c : configuration) {
    const std::string bus = text(c, "bus"), line = text(c, "line");
    const Json* d = nullptr;
    for (const Json& e : member(design, "ced"))
      if (text(e, "bus") == bus && text(e, "line") == line) d = &e;
    const Json& need = member(c, "rating_needed");
    if (text(c, "law") == "all_incident") {  // every incident line, barrier gain: no σ, no γMax
      out += "<tr>" + td(esc(bus)) + td("every incident line (eq. (51), C " + num(number(c, "C")) + ")") + td("") +
             td("") + td("") + td("") + td("") + td("∞") + tdNum(number(c, "epsilon")) +
             yesNoCell(flag(c, "within_rating", true), true) +
             td(need.is_array() && need.size() == 2 ? range(number(need[0]), number(need[1])) : "") + "</tr>\n";
      if (!text(c, "epsilon_reason").empty())
        reasons += "<li>bus " + esc(bus) + ": " + esc(text(c, "epsilon_reason")) + "</li>\n";
      continue;
    }
    out += "<tr>" + td(esc(bus)) + td(esc(line)) + td(esc(html::otherEnd(diagram, line, bus))) +
           td(d ? esc(text(*d, "placement")) : "") + (d ? tdNum(number(*d, "tau_max")) : td("")) +
           (d ? tdNum(number(*d, "tau_min")) : td("")) + (d ? tdNum(number(*d, "gamma_max_required")) : td("")) +
           tdNum(number(c, "gamma_max")) + tdNum(number(c, "epsilon")) + yesNoCell(flag(c, "within_rating", true), true) +
           td(need.is_array() && need.size() == 2 ? range(number(need[0]), number(need[1])) : "") + "</tr>\n";
    if (!text(c, "epsilon_reason").empty())
      reasons += "<li>bus " + esc(bus) + ": " + esc(text(c, "epsilon_reason")) + "</li>\n";
  }
  out += "</table>\n";
  out += "<p class=\"sub\">Plain droop buses: " + esc(joined(strings(member(design, "droop_buses")))) +
         "; γMax margin " + num(number(design, "gamma_margin")) + ".</p>\n";
  if (!reasons.empty()) out += "<h4>How ε was chosen</h4>\n<ul class=\"sub\">\n" + reasons + "</ul>\n";
  for (const std::string& p : strings(member(report, "rating_problems")))
    out += "<p class=\"note\">" + esc(p) + "</p>\n";
  return out;
}

// "; N runs extended past their duration", when any was (docs/verification.md).
std::string extendedNote(const Json& report) {
  const Json& n = member(report, "extended_runs");
  if (!n.is_number_unsigned() || n.get<std::size_t>() == 0) return {};
  const std::size_t runs = n.get<std::size_t>();
  std::string note = "; ";
  note += std::to_string(runs);
  note += runs == 1 ? " run was" : " runs were";
  note += " still settling at the end and extended";
  return note;
}

std::string scenarioTable(const Json& report, const std::vector<html::PlottedScenario>& plotted) {
  const Json& scenarios = member(report, "scenarios");
  std::string out = "<section id=\"scenarios\">\n<h2>Verification: every scenario under CED and plain droop</h2>\n";
  if (!scenarios.is_array() || scenarios.empty()) return out + "<p>No scenario was verified.</p>\n</section>\n";
  out += "<p class=\"sub\">" + std::to_string(scenarios.size()) +
         " scenarios (the file's, per-line stress extremes and random samples of the range; generated ones last " +
         num(number(report, "generated_duration")) + " s" + extendedNote(report) +
         "). Plotted in full above: " + std::to_string(plotted.size()) + " (linked)." +
         (scenarios.size() > kTableRowsShown ? " Shown: the " + std::to_string(kTableRowsShown) +
                                                   " most loaded under CED (plain droop without a configuration); the "
                                                   "others below."
                                             : std::string()) +
         "</p>\n";
  const std::string header =
      "<tr><th>#</th><th>scenario</th><th>origin</th><th>CED synchronized</th>"
      "<th>CED max |P|/pmax</th><th>CED within rating</th><th>droop synchronized</th><th>droop phase slip</th>"
      "<th>Thm 3.1 λ*</th><th>equilibrium excluded</th></tr>\n";
  std::vector<std::string> rows;
  std::vector<double> score;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Json& s = scenarios[i];
    const Json& ced = member(s, "ced");
    const Json& droop = member(s, "droop");
    bool is_plotted = false;
    for (const html::PlottedScenario& p : plotted) is_plotted = is_plotted || p.index == i;
    const std::string name = esc(text(s, "name"));
    const html::LineLoading loading = html::worstLoading(ced);
    bool within = true;
    for (const Json& c : member(ced, "ced")) within = within && flag(c, "within_rating", true);
    const Json& slip = member(droop, "phase_slip");
    const Json& t31 = member(s, "theorem_3_1");
    rows.push_back("<tr><td class=\"num\">" + std::to_string(i + 1) + "</td>" +
           td(is_plotted ? "<a href=\"#scenario-" + std::to_string(i) + "\">" + name + "</a>" : name) +
           td(esc(text(s, "origin"))) +
           (ced.is_null() ? td("not run") + td("") + td("")
                          : yesNoCell(flag(ced, "synchronized"), true) + "<td class=\"num" +
                                std::string(loading.ratio > 1.001 ? " bad" : "") + "\">" + num(loading.ratio) + " (" +
                                esc(loading.line) + ")</td>" + yesNoCell(within, true)) +
           yesNoCell(flag(droop, "synchronized"), true) +
           td(flag(slip, "detected") ? "t = " + formatNumber(number(slip, "time"), 2) + " s, " +
                                           esc(joined(strings(member(slip, "lines"))))
                                     : "") +
           tdNum(number(t31, "loadability")) + td(flag(t31, "equilibrium_excluded") ? "yes" : "no") + "</tr>\n");
    const bool failed = !ced.is_null() && (!flag(ced, "synchronized") || loading.ratio > 1.001);
    score.push_back((is_plotted || failed ? 1e300 : 0.0) +
                    (ced.is_null() ? html::worstLoading(droop).ratio : loading.ratio));
  }
  out += collapsedTable(header, rows, score, "scenarios");
  return out + "</section>\n";
}

// Every line's worst loading under both controls (issue 11: line limits are why CED exists).
std::string lineLoadingTable(const Json& report) {
  const Json& rows = member(report, "line_loading");
  if (!rows.is_array() || rows.empty()) return {};
  std::string out = "<section id=\"line-loading\">\n<h2>Line loading: CED and plain droop</h2>\n<p class=\"sub\">Per "
                    "line, the largest max |P|/pmax over every verified scenario, and the scenario attaining it." +
                    std::string(rows.size() > kTableRowsShown ? " Shown: the " + std::to_string(kTableRowsShown) +
                                                                    " most loaded lines (either control); the others below."
                                                              : "") +
                    "</p>\n";
  const std::string header = "<tr><th>line</th><th>CED max |P|/pmax</th><th>CED scenario</th>"
                             "<th>plain droop max |P|/pmax</th><th>plain droop scenario</th></tr>\n";
  const auto cell = [](double ratio) {
    return "<td class=\"num" + std::string(ratio > 1.001 ? " bad" : "") + "\">" + num(ratio) + "</td>";
  };
  std::vector<std::string> html_rows;
  std::vector<double> score;
  for (const Json& r : rows) {
    html_rows.push_back("<tr>" + td(esc(text(r, "line"))) +
                        (member(r, "ced_max_loading").is_null() ? td("not run") : cell(number(r, "ced_max_loading"))) +
                        td(esc(text(r, "ced_scenario"))) + cell(number(r, "droop_max_loading")) +
                        td(esc(text(r, "droop_scenario"))) + "</tr>\n");
    const double ced = member(r, "ced_max_loading").is_null() ? 0.0 : number(r, "ced_max_loading");
    score.push_back(std::max(std::isfinite(ced) ? ced : 0.0, number(r, "droop_max_loading")));
  }
  out += collapsedTable(header, html_rows, score, "lines");
  return out + "</section>\n";
}

}  // namespace

std::optional<std::string> notARunReport(const nlohmann::ordered_json& document) {
  if (!document.is_object()) return "the document is not a JSON object";
  const Json& command = member(document, "command");
  if (!command.is_string()) return "the document has no \"command\" field: it is not a cedplan report";
  if (command.get<std::string>() != "run")
    return "it is the report of `cedplan " + command.get<std::string>() + "`, not of `cedplan run`";
  for (const char* field : {"verdict", "design", "configuration", "scenarios"})
    if (!document.contains(field)) return std::string("the run report has no \"") + field + "\" field";
  if (!member(document, "scenarios").is_array()) return "its \"scenarios\" field is not an array";
  return std::nullopt;
}

bool runReportHasSeries(const nlohmann::ordered_json& report) {
  for (const Json& s : member(report, "scenarios"))
    if (html::hasSeries(s)) return true;
  return false;
}

std::string htmlReport(const nlohmann::ordered_json& report, const HtmlReportOptions& options) {
  const std::string name = text(report, "network", "network");
  NetworkDiagramSpec diagram = html::diagramFromReport(report, "network-diagram", "Network: " + name);
  // Taller for larger networks: 440 px up to a dozen buses, then 14 px per bus, at most 900.
  diagram.height = std::clamp(440.0 + 14.0 * (static_cast<double>(diagram.buses.size()) - 12.0), 440.0, 900.0);
  const std::vector<html::PlottedScenario> plotted = html::chooseScenarios(report, options.plotted_scenarios);
  const Json& design = member(report, "design");
  std::string out;
  out.reserve(1 << 20);
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<meta name=\"generator\" content=\"cedplan\">\n<title>cedplan run: " +
         esc(name) + "</title>\n<style>" + std::string(html::styleSheet()) + "</style>\n</head>\n<body>\n<main>\n";
  out += "<h1>cedplan run: " + esc(name) + "</h1>\n<p class=\"sub\">Design and verification report made from the "
         "JSON of <code>cedplan run</code>. Self-contained: no script, no external resources; flows and powers in "
         "p.u., frequencies in rad/s, time in s.</p>\n";
  out += verdictBox(report, diagram);
  out += diagramSection(diagram);
  out += "<section id=\"design\">\n<h2>Design</h2>\n";
  if (!flag(design, "valid")) out += "<p class=\"note\">" + esc(text(design, "reason")) + "</p>\n";
  out += "<div class=\"cols\"><div>" + boundsTable(design) + "</div><div>" + checksTable(design) +
         searchSection(design) + "</div></div>\n" + configurationSection(report, diagram);
  for (const std::string& p : strings(member(report, "problems"))) out += "<p class=\"note\">" + esc(p) + "</p>\n";
  out += "</section>\n";
  out += "<section id=\"plots\">\n<h2>Scenarios plotted: CED and plain droop side by side</h2>\n";
  if (!runReportHasSeries(report))
    out += "<p class=\"note\" id=\"no-series\">This run report has no time series, so there are no plots: rerun with "
           "<code>cedplan run NET --series</code> (or <code>--html REPORT.html</code>, which collects them).</p>\n";
  const html::PlotLimits limits{options.series_per_chart};
  for (const html::PlottedScenario& p : plotted)
    out += html::scenarioSection(member(report, "scenarios")[p.index], p, diagram, limits);
  out += "</section>\n";
  out += lineLoadingTable(report);
  out += scenarioTable(report, plotted);
  out += "</main>\n</body>\n</html>\n";
  return out;
}

}  // namespace cedplan
