#include "html_scenario_plots.hpp"

#include <algorithm>
#include <cmath>

#include "cedplan/report/line_chart.hpp"
#include "cedplan/simulation/verification.hpp"
#include "cedplan/report/svg_writer.hpp"
#include "html_diagram_input.hpp"

namespace cedplan::html {

namespace {

constexpr double kChartWidth = 560.0;
constexpr double kChartHeight = 250.0;
// Smallest y spans drawn: below these a trace is flat for an engineer, and must look flat.
constexpr double kFrequencySpan = 0.01;  // rad/s
constexpr double kPowerSpan = 0.1;       // p.u.
constexpr double kGainSpan = 0.5;

std::string yesNo(bool v) { return v ? "yes" : "no"; }
// For people: 4 significant digits, and round-off (|x| < 1e-9) shown as 0.
std::string num(double v) { return formatSignificant(std::fabs(v) < 1e-9 ? 0.0 : v, 4); }

bool cedFailed(const Json& scenario) {
  const Json& ced = member(scenario, "ced");
  if (ced.is_null()) return false;  // a droop-only audit: no CED run to fail
  if (parseEnum<SimulationStatus>(text(ced, "status")) != SimulationStatus::Ok || !flag(ced, "synchronized")) return true;
  for (const Json& l : member(ced, "lines"))
    if (flag(l, "violated")) return true;
  return !member(ced, "violated_lines").empty();  // a run's summary (run --detail summary)
}

bool cedOutsideRating(const Json& scenario) {
  for (const Json& c : member(member(scenario, "ced"), "ced"))
    if (!flag(c, "within_rating", true)) return true;
  return false;
}

// One chart's data: series of one block of a run's series, by the ids of `names`.
struct Block {
  const char* ids;     // "buses", "lines", "inverters", "ced"
  const char* values;  // "delta_omega", "p_line", "p_g", "gamma"
};

std::vector<double> timeAxis(const Json& run) {
  std::vector<double> t;
  for (const Json& v : member(member(run, "series"), "t")) t.push_back(number(v));
  return t;
}

// Which ids of a block to draw: all, or the `limit` most varying (in either run) plus `always`.
std::vector<std::string> chosenIds(const Json& ced_run, const Json& droop_run, const Block& block, std::size_t limit,
                                   const std::vector<std::string>& always, std::size_t& left_out) {
  std::vector<std::string> ids = strings(member(member(ced_run, "series"), block.ids));
  for (const std::string& id : strings(member(member(droop_run, "series"), block.ids)))
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  left_out = 0;
  if (ids.size() <= limit) return ids;
  std::vector<double> spread(ids.size(), 0.0);
  for (const Json* run : {&ced_run, &droop_run}) {
    const Json& s = member(*run, "series");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::size_t c = indexOf(member(s, block.ids), ids[i]);
      if (c == std::string::npos) continue;
      const auto e = finiteExtent(column(member(s, block.values), c));
      if (e) spread[i] = std::max(spread[i], e->max - e->min);
    }
  }
  std::vector<std::size_t> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool ka = std::find(always.begin(), always.end(), ids[a]) != always.end();
    const bool kb = std::find(always.begin(), always.end(), ids[b]) != always.end();
    if (ka != kb) return ka;
    return spread[a] > spread[b];
  });
  order.resize(limit);
  std::sort(order.begin(), order.end());
  std::vector<std::string> chosen;
  for (const std::size_t i : order) chosen.push_back(ids[i]);
  left_out = ids.size() - chosen.size();
  return chosen;
}

std::vector<ChartSeries> seriesOf(const Json& run, const Block& block, const std::vector<std::string>& ids,
                                  const std::vector<std::string>& palette_ids, const std::string& label_prefix) {
  std::vector<ChartSeries> out;
  const Json& s = member(run, "series");
  const std::vector<double> t = timeAxis(run);
  for (const std::string& id : ids) {
    const std::size_t c = indexOf(member(s, block.ids), id);
    if (c == std::string::npos) continue;
    const auto colour = std::find(palette_ids.begin(), palette_ids.end(), id) - palette_ids.begin();
    out.push_back({label_prefix + id, t, column(member(s, block.values), c), seriesColor(static_cast<std::size_t>(colour))});
  }
  return out;
}

std::string leftOutNote(std::size_t left_out) {
  return left_out == 0 ? std::string() : " (" + std::to_string(left_out) + " steadier series not drawn)";
}

// Two charts side by side (CED | plain droop), with a shared y range when `share`.
// The CED chart beside plain droop's; with no CED run (a droop-only audit) plain droop's alone.
std::string chartRow(LineChartSpec ced, LineChartSpec droop, bool share, bool ced_ran = true) {
  if (!ced_ran)
    return "<div class=\"chart-row\">\n<div class=\"chart-cell note\">CED: not run (no valid design)</div>\n"
           "<figure class=\"chart-cell\">" + lineChartSvg(droop) + "</figure>\n</div>\n";
  if (share) {
    const auto range = unite(chartYExtent(ced), chartYExtent(droop));
    ced.y_range = range;
    droop.y_range = range;
  }
  return "<div class=\"chart-row\">\n<figure class=\"chart-cell\">" + lineChartSvg(ced) +
         "</figure>\n<figure class=\"chart-cell\">" + lineChartSvg(droop) + "</figure>\n</div>\n";
}

LineChartSpec baseSpec(const std::string& id, const std::string& title, const std::string& y_label, double min_span) {
  LineChartSpec spec;
  spec.id = id;
  spec.title = title;
  spec.x_label = "t (s)";
  spec.y_label = y_label;
  spec.width = kChartWidth;
  spec.height = kChartHeight;
  spec.min_y_span = min_span;
  return spec;
}

std::string runFacts(const Json& run, bool ced) {
  const LineLoading loading = worstLoading(run);
  std::string out = "<li>synchronized: <b>" + yesNo(flag(run, "synchronized")) + "</b>";
  if (text(run, "start") == "given_state") out += " (started from the scenario's given initial state)";
  if (parseEnum<SimulationStatus>(text(run, "status", "ok")) != SimulationStatus::Ok) out += " (simulation " + escapeXml(text(run, "status")) + ")";
  out += "</li><li>max |P|/pmax " + formatNumber(loading.ratio, 3) + " on " + escapeXml(loading.line) + "</li>";
  const Json& slip = member(run, "phase_slip");
  if (flag(slip, "detected")) {
    std::string lines;
    for (const std::string& l : strings(member(slip, "lines"))) lines += (lines.empty() ? "" : ", ") + l;
    out += "<li>phase slip at t = " + formatNumber(number(slip, "time"), 2) + " s across " + escapeXml(lines) +
           (flag(slip, "resynchronized") ? "; resynchronized after it (the groups re-locked at another winding)" : "") +
           "</li>";
  } else if (flag(run, "synchronized")) {
    out += "<li>settles by t = " + formatNumber(number(run, "settling_time"), 2) + " s</li>";
  } else {
    out += "<li>not settled (" + escapeXml(text(run, "synchronization")) + "): frequency spread " +
           num(number(run, "final_frequency_spread")) + " rad/s at t = " +
           formatNumber(number(run, "end_time"), 2) + " s</li>";
  }
  if (member(run, "extended_to").is_number())
    out += "<li>still settling at its nominal end (t = " + formatNumber(number(run, "nominal_duration"), 2) +
           " s): extended to t = " + formatNumber(number(run, "extended_to"), 2) + " s</li>";
  if (ced)
    for (const Json& c : member(run, "ced"))
      out += "<li>bus " + escapeXml(text(c, "bus")) + ": γ peak " + num(number(c, "gamma_peak")) + " of γMax " + num(number(c, "gamma_max")) +
             ", P_G in [" + num(number(c, "pg_min_seen")) + ", " + num(number(c, "pg_max_seen")) +
             "]" + (flag(c, "within_rating", true) ? "" : " <span class=\"bad\">outside its rating</span>") + "</li>";
  return out;
}

}  // namespace

bool isSummary(const Json& scenario) { return text(scenario, "detail") == "summary"; }

LineLoading worstLoading(const Json& run) {
  LineLoading worst;
  if (const Json& w = member(run, "worst_line"); w.is_object() && !run.contains("lines")) {  // a run's summary
    const double ratio = number(w, "max_abs_flow") / number(w, "pmax");
    if (std::isfinite(ratio)) worst = {ratio, text(w, "id")};
    return worst;
  }
  for (const Json& l : member(run, "lines")) {
    const double ratio = number(l, "max_abs_flow") / number(l, "pmax");
    if (std::isfinite(ratio) && ratio > worst.ratio) worst = {ratio, text(l, "id")};
  }
  return worst;
}

bool hasSeries(const Json& scenario) {
  return member(member(scenario, "ced"), "series").is_object() || member(member(scenario, "droop"), "series").is_object();
}

std::vector<PlottedScenario> chooseScenarios(const Json& report, std::size_t limit) {
  const Json& scenarios = member(report, "scenarios");
  std::vector<PlottedScenario> chosen;
  if (!scenarios.is_array()) return chosen;
  const std::size_t n = scenarios.size();
  const auto add = [&](std::size_t i, const std::string& why) {
    if (chosen.size() >= limit) return;
    for (const PlottedScenario& p : chosen)
      if (p.index == i) return;
    chosen.push_back({i, why});
  };
  // Indices of the scenarios kept in full (a summary has no per-line results or series to plot)
  // ordered by a score, largest first (ties: report order).
  const auto byScore = [&](auto score) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < n; ++i)
      if (!isSummary(scenarios[i])) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score(a) > score(b); });
    return order;
  };
  const auto cedLoading = [&](std::size_t i) { return worstLoading(member(scenarios[i], "ced")).ratio; };
  const std::vector<std::size_t> in_order = byScore([](std::size_t) { return 0.0; });
  const std::vector<std::size_t> by_loading = byScore(cedLoading);
  for (const std::size_t i : in_order)
    if (parseEnum<ScenarioOrigin>(text(scenarios[i], "origin")) == ScenarioOrigin::File) add(i, "from the network file");
  std::size_t failures = 0;
  for (const std::size_t i : by_loading)
    if (cedFailed(scenarios[i]) && failures++ < 3) add(i, "fails under CED");
  std::size_t worst = 0;
  for (const std::size_t i : by_loading)
    if (!cedFailed(scenarios[i]) && worst++ < 2) add(i, "largest |P|/pmax under CED");
  for (const std::size_t i : by_loading)
    if (cedOutsideRating(scenarios[i])) {
      add(i, "a CED inverter leaves its rating");
      break;
    }
  std::size_t losses = 0;
  for (const std::size_t i : in_order)
    if (!flag(member(scenarios[i], "droop"), "synchronized", true) && losses++ < 2)
      add(i, "plain droop loses synchronization");
  return chosen;
}

std::string scenarioSection(const Json& scenario, const PlottedScenario& plotted, const NetworkDiagramSpec& diagram,
                            const PlotLimits& limits) {
  const std::string name = text(scenario, "name");
  const std::string id = "scenario-" + std::to_string(plotted.index);
  const Json& ced = member(scenario, "ced");
  const Json& droop = member(scenario, "droop");
  std::string out = "<section class=\"scenario\" id=\"" + id + "\">\n<h3>Scenario " + escapeXml(name) +
                    " <span class=\"tag\">" + escapeXml(text(scenario, "origin")) + "</span> <span class=\"why\">" +
                    escapeXml(plotted.why) + "</span></h3>\n";
  const Json& t31 = member(scenario, "theorem_3_1");
  out += "<div class=\"facts\"><div><h4>CED configuration</h4><ul>" +
         (ced.is_null() ? std::string("<li>not run: no valid design, plain droop audited only</li>") : runFacts(ced, true)) +
         "</ul></div><div><h4>Plain droop</h4><ul>" + runFacts(droop, false) +
         "</ul></div><div><h4>Theorem 3.1</h4><ul><li>loadability λ* = " +
         formatSignificant(number(t31, "loadability"), 4) + (flag(t31, "exact") ? " (exact: radial)" : "") +
         "</li><li>equilibrium excluded: <b>" + yesNo(flag(t31, "equilibrium_excluded")) +
         "</b></li><li>droop outcome consistent: " + yesNo(flag(t31, "droop_outcome_consistent", true)) +
         "</li></ul></div></div>\n";
  if (const auto cut = criticalCut(scenario); cut && flag(t31, "equilibrium_excluded")) {
    NetworkDiagramSpec with_cut = diagram;
    with_cut.id = id + "-cut";
    with_cut.title = "Critical cut of Theorem 3.1 for " + name;
    with_cut.cut = cut;
    with_cut.width = 760.0;
    with_cut.height = 360.0;
    with_cut.label_lines = false;
    out += "<figure class=\"diagram cut\">" + networkDiagramSvg(with_cut) + "</figure>\n";
  }
  if (!hasSeries(scenario)) {
    out += "<p class=\"note\">No time series in this report: rerun with <code>--series</code> to see the plots.</p>\n";
    return out + "</section>\n";
  }
  out += "<div class=\"chart-row heads\"><div>CED configuration</div><div>plain droop (no CED)</div></div>\n";

  std::vector<std::string> bus_palette, line_palette, key_lines;
  for (const DiagramBus& b : diagram.buses) bus_palette.push_back(b.id);
  for (const DiagramLine& l : diagram.lines) {
    line_palette.push_back(l.id);
    if (l.key) key_lines.push_back(l.id);
  }
  if (bus_palette.empty()) bus_palette = strings(member(member(droop, "series"), "buses"));
  if (line_palette.empty()) line_palette = strings(member(member(droop, "series"), "lines"));
  const auto pair = [&](const Block& block, const std::vector<std::string>& always, std::size_t& left_out) {
    return chosenIds(ced, droop, block, limits.series_per_chart, always, left_out);
  };

  // Bus frequencies.
  std::size_t left_out = 0;
  const Block frequencies{"buses", "delta_omega"};
  const std::vector<std::string> buses = pair(frequencies, {}, left_out);
  LineChartSpec f_ced = baseSpec(id + "-ced-dw", "Bus frequencies Δω, CED" + leftOutNote(left_out), "Δω (rad/s)",
                                 kFrequencySpan);
  LineChartSpec f_droop = baseSpec(id + "-droop-dw", "Bus frequencies Δω, plain droop" + leftOutNote(left_out),
                                   "Δω (rad/s)", kFrequencySpan);
  f_ced.series = seriesOf(ced, frequencies, buses, bus_palette, "bus ");
  f_droop.series = seriesOf(droop, frequencies, buses, bus_palette, "bus ");
  out += chartRow(std::move(f_ced), std::move(f_droop), false, !ced.is_null());

  // Line flows with ±pmax: one reference pair per line drawn, merged where lines share pmax.
  const Block flows{"lines", "p_line"};
  const std::vector<std::string> lines = pair(flows, key_lines, left_out);
  // Lossy lines carry different flows at their two ends: the plot is of the from end (the JSON
  // series has both, p_line and p_line_to).
  const std::string end_note = member(droop, "lossy_note").is_string() ? " (from end; lossy lines)" : "";
  LineChartSpec p_ced =
      baseSpec(id + "-ced-p", "Line flows P" + end_note + ", CED" + leftOutNote(left_out), "P (p.u.)", kPowerSpan);
  LineChartSpec p_droop = baseSpec(id + "-droop-p", "Line flows P" + end_note + ", plain droop" + leftOutNote(left_out),
                                   "P (p.u.)", kPowerSpan);
  p_ced.series = seriesOf(ced, flows, lines, line_palette, "");
  p_droop.series = seriesOf(droop, flows, lines, line_palette, "");
  std::vector<std::pair<double, std::vector<std::string>>> pmax_groups;
  for (const Json& l : member(ced, "lines")) {
    const std::string lid = text(l, "id");
    if (std::find(lines.begin(), lines.end(), lid) == lines.end()) continue;
    const double pmax = number(l, "pmax");
    auto group = std::find_if(pmax_groups.begin(), pmax_groups.end(), [&](const auto& g) { return g.first == pmax; });
    if (group == pmax_groups.end()) {
      pmax_groups.push_back({pmax, {lid}});
    } else {
      group->second.push_back(lid);
    }
  }
  for (const auto& [pmax, members] : pmax_groups) {
    std::string names;
    for (const std::string& m : members) names += (names.empty() ? "" : ", ") + m;
    const std::string colour = members.size() == 1
        ? seriesColor(static_cast<std::size_t>(std::find(line_palette.begin(), line_palette.end(), members[0]) -
                                               line_palette.begin()))
        : std::string("#6b7280");
    for (const double sign : {1.0, -1.0}) {
      const ChartReference r{sign * pmax, (sign > 0 ? "+pmax " : "−pmax ") + names, colour, "6 4"};
      p_ced.references.push_back(r);
      p_droop.references.push_back(r);
    }
  }
  p_ced.legend_notes = p_droop.legend_notes = {{"6 4", "±pmax of the lines named"}};
  out += chartRow(std::move(p_ced), std::move(p_droop), true, !ced.is_null());

  // Inverter powers with P_F (Theorem 6.2) of each plain droop inverter.
  const Block powers{"inverters", "p_g"};
  const std::vector<std::string> inverters = pair(powers, {}, left_out);
  LineChartSpec g_ced =
      baseSpec(id + "-ced-pg", "Inverter powers P_G, CED" + leftOutNote(left_out), "P_G (p.u.)", kPowerSpan);
  LineChartSpec g_droop =
      baseSpec(id + "-droop-pg", "Inverter powers P_G, plain droop" + leftOutNote(left_out), "P_G (p.u.)", kPowerSpan);
  g_ced.series = seriesOf(ced, powers, inverters, bus_palette, "bus ");
  g_droop.series = seriesOf(droop, powers, inverters, bus_palette, "bus ");
  for (auto [run, spec] : {std::pair{&ced, &g_ced}, std::pair{&droop, &g_droop}})
    for (const Json& b : member(*run, "buses")) {
      const double p_f = number(b, "p_f");
      const std::string bid = text(b, "id");
      if (!std::isfinite(p_f) || std::find(inverters.begin(), inverters.end(), bid) == inverters.end()) continue;
      const auto colour = std::find(bus_palette.begin(), bus_palette.end(), bid) - bus_palette.begin();
      spec->references.push_back({p_f, "", seriesColor(static_cast<std::size_t>(colour)), "2 3"});
    }
  g_ced.legend_notes = g_droop.legend_notes = {{"2 3", "P_F of each plain droop inverter (Thm 6.2)"}};
  out += chartRow(std::move(g_ced), std::move(g_droop), true, !ced.is_null());

  // γ of each CED line; plain droop has none.
  const Json& ced_series = member(ced, "series");
  LineChartSpec gamma = baseSpec(id + "-ced-gamma", "Adaptive gain γ of each CED line", "γ (dimensionless)", kGainSpan);
  const std::vector<double> t = timeAxis(ced);
  const std::vector<std::string> ced_ids = strings(member(ced_series, "ced"));
  for (std::size_t i = 0; i < ced_ids.size(); ++i) {
    const std::string bus = ced_ids[i].substr(0, ced_ids[i].find('@'));
    const auto colour = std::find(bus_palette.begin(), bus_palette.end(), bus) - bus_palette.begin();
    const std::string line = ced_ids[i].find('@') == std::string::npos ? "" : ced_ids[i].substr(ced_ids[i].find('@') + 1);
    gamma.series.push_back({"γ bus " + bus + " on " + line, t, column(member(ced_series, "gamma"), i),
                            seriesColor(static_cast<std::size_t>(colour))});
  }
  // One reference per distinct γMax, naming its buses (a symmetric pair shares one).
  std::vector<std::pair<double, std::string>> gamma_max;
  for (const Json& c : member(ced, "ced")) {
    const double g = number(c, "gamma_max");
    auto it = std::find_if(gamma_max.begin(), gamma_max.end(), [&](const auto& e) { return e.first == g; });
    if (it == gamma_max.end()) {
      gamma_max.push_back({g, text(c, "bus")});
    } else {
      it->second += ", " + text(c, "bus");
    }
  }
  for (const auto& [g, buses_of] : gamma_max)
    gamma.references.push_back({g, "γMax " + formatSignificant(g, 3) + " (bus " + buses_of + ")", "#6b7280", "6 4"});
  gamma.references.push_back({1.0, "", "#9ca3af", "2 3"});
  if (gamma.series.empty()) {
    out += "<p class=\"note\">No CED inverter in this configuration: γ ≡ 1 everywhere.</p>\n";
  } else {
    out += "<div class=\"chart-row\">\n<figure class=\"chart-cell\">" + lineChartSvg(gamma) +
           "</figure>\n<div class=\"chart-cell note\">Plain droop has no adaptive gain (γ ≡ 1). γ rises from 1 "
           "once |P| of the enforced line passes (1 − ε)·pmax and reaches γMax at pmax (eq. 138).</div>\n</div>\n";
  }
  return out + "</section>\n";
}

}  // namespace cedplan::html
