// html_report on the six-bus radial example's run report: verdict, sections, the critical cut
// of load-shift-to-bus-4, plots, no URL, byte-identical output; a report without series.
#include <catch2/catch.hpp>
#include <regex>
#include <string>

#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/html_report.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/simulation_report.hpp"
#include "cedplan/simulation/main_job.hpp"
#include "support/json_schema.hpp"

using namespace cedplan;
using json = nlohmann::ordered_json;

namespace {

// The run report of examples/six_bus_radial.yaml with only the file's scenario (fast).
json sixBusRunReport(bool series) {
  const Network network = loadNetwork(cedplan::testing::sourcePath("examples/six_bus_radial.yaml"));
  MainJobOptions options;
  options.verification.samples = 0;
  options.verification.stress = false;
  options.verification.simulation.series = series;
  options.verification.simulation.series_samples = 200;
  const MainJob job = runMainJob(network, options);
  return runReport(network, options.design, job, series);
}

const json& withSeries() {
  static const json report = sixBusRunReport(true);  // one main job for the test cases below
  return report;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The text of the element with id="<id>" up to its closing </section>.
std::string section(const std::string& html, const std::string& id) {
  const std::size_t at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return {};
  return html.substr(at, html.find("</section>", at) - at);
}

}  // namespace

TEST_CASE("html: the verdict box names the verdict and the figures that matter", "[report][html]") {
  const std::string html = htmlReport(withSeries());
  REQUIRE(html.rfind("<!DOCTYPE html>", 0) == 0);
  const std::string verdict = section(html, "verdict");
  REQUIRE_FALSE(verdict.empty());
  // Only the file's scenario is simulated (and the four duty corners): both CED inverters stay
  // within [-1, 1] in the file's scenario, but the worst case over the range (a bound, issue 11)
  // needs [-1.0100, 3.0055] at the epsilon chosen by it (0.01): a sample never decides the rating.
  CHECK(html.find("data-verdict=\"needs_larger_ced_rating\"") != std::string::npos);
  CHECK(verdict.find("Verdict: needs_larger_ced_rating") != std::string::npos);
  CHECK(verdict.find("{3-4}") != std::string::npos);  // key lines
  CHECK(verdict.find("γMax 5.5") != std::string::npos);  // symmetric: 5 x 1.1 (SPEC §8)
  CHECK(verdict.find("σ = 4") != std::string::npos);
  CHECK(verdict.find("τMax 3.141") != std::string::npos);  // SPEC §8: 3.140606
  CHECK(verdict.find("5 of 5</span>") != std::string::npos);  // scenarios held: the file's and 4 duty corners
  CHECK(verdict.find("CED inverter at bus 3 needs [-1.0100, 3.0055] (rated [-1.0000, 1.0000])") != std::string::npos);
  CHECK(verdict.find("lost synchronization in 3") != std::string::npos);  // plain droop, of the 5
  CHECK(verdict.find("data-rating-status=\"needs_larger_ced_rating\"") != std::string::npos);
  CHECK(verdict.find("What to change") != std::string::npos);  // the remedies
  CHECK(verdict.find("rate_ced_inverter") != std::string::npos);
  // The verdict comes first, before the diagram and the tables.
  CHECK(html.find("id=\"verdict\"") < html.find("id=\"network\""));
}

TEST_CASE("html: every section is present", "[report][html]") {
  const std::string html = htmlReport(withSeries());
  for (const char* id : {"verdict", "network", "design", "scenarios", "plots", "scenario-0"}) {
    INFO(id);
    CHECK_FALSE(section(html, id).empty());
  }
  CHECK(html.find("Bounds on line flows (LP relaxation with the angle law) for key lines {3-4}") != std::string::npos);
  CHECK(html.find("Key line search") != std::string::npos);
  CHECK(html.find("Configuration: CED inverters") != std::string::npos);
  // The network diagram: six buses, five lines, key line 3-4.
  const std::string network = section(html, "network");
  CHECK(count(network, "class=\"bus-group\"") == 6);
  CHECK(count(network, "class=\"line-group\"") == 5);
  CHECK(network.find("class=\"line key\"") != std::string::npos);
}

TEST_CASE("html: load-shift-to-bus-4 shows the critical cut {1, 2, 3} via 3-4 and both runs' plots",
          "[report][html]") {
  const std::string html = htmlReport(withSeries());
  const std::string scenario = section(html, "scenario-0");
  REQUIRE(scenario.find("Scenario load-shift-to-bus-4") != std::string::npos);
  for (const char* b : {"1", "2", "3"}) CHECK(count(scenario, "data-cut-bus=\"" + std::string(b) + "\"") == 1);
  CHECK(count(scenario, "data-cut-bus=") == 3);
  CHECK(count(scenario, "data-cut-line=\"3-4\"") == 1);
  CHECK(count(scenario, "data-cut-line=") == 1);
  CHECK(scenario.find("|ΔP_C| = 1.75 &gt; capacity 1.5") != std::string::npos);  // SPEC §4's worked example
  // Seven charts: Δω, P, P_G for CED and droop, and γ of the CED lines.
  CHECK(count(scenario, "class=\"chart\"") == 7);
  for (const char* axis : {">Δω (rad/s)<", ">P (p.u.)<", ">P_G (p.u.)<", ">t (s)<"})
    CHECK(scenario.find(axis) != std::string::npos);
  // Every chart draws something: each frame reports a positive number of drawn points.
  const std::regex drawn("data-drawn-points=\"([0-9]+)\"");
  std::size_t frames = 0;
  for (auto it = std::sregex_iterator(scenario.begin(), scenario.end(), drawn); it != std::sregex_iterator(); ++it) {
    ++frames;
    CHECK(std::stoul((*it)[1].str()) > 0);
  }
  CHECK(frames == 7);
  CHECK(scenario.find("+pmax 3-4") != std::string::npos);
  CHECK(scenario.find("γMax 5.5 (bus 3, 4)") != std::string::npos);
  CHECK(scenario.find("P_F of each plain droop inverter") != std::string::npos);
}

TEST_CASE("html: self-contained (no URL, no script) and byte-identical for the same report", "[report][html]") {
  const std::string html = htmlReport(withSeries());
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find(" src=") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(htmlReport(withSeries()) == html);
  // Through JSON text and back (what `cedplan report` reads): the same bytes.
  CHECK(htmlReport(json::parse(toJsonText(withSeries()))) == html);
  CHECK(html.size() < 2'000'000);
}

TEST_CASE("html: a run report without series gives tables and a note to rerun with --series", "[report][html]") {
  const json report = sixBusRunReport(false);
  CHECK_FALSE(runReportHasSeries(report));
  CHECK(runReportHasSeries(withSeries()));
  const std::string html = htmlReport(report);
  CHECK(html.find("rerun with") != std::string::npos);
  CHECK(html.find("--series") != std::string::npos);
  CHECK(html.find("<polyline") == std::string::npos);
  CHECK(html.find("data-verdict=\"needs_larger_ced_rating\"") != std::string::npos);  // the duty bound (issue 11)
  CHECK_FALSE(section(html, "scenario-0").empty());  // facts and the cut diagram still shown
}

TEST_CASE("html: the run report with its topology block matches the run schema", "[report][html]") {
  const json& report = withSeries();
  REQUIRE(report.contains("topology"));
  CHECK(report["topology"]["buses"].size() == 6);
  CHECK(report["topology"]["lines"][2]["id"] == "3-4");
  CHECK(cedplan::testing::schemaViolations(nlohmann::json::parse(report.dump()), "run.schema.json").empty());
}

TEST_CASE("notARunReport: other reports and non-objects are refused with a reason", "[report][html]") {
  CHECK_FALSE(notARunReport(withSeries()));
  CHECK(notARunReport(json::array()).value() == "the document is not a JSON object");
  CHECK(notARunReport(json{{"command", "bounds"}}).value().find("`cedplan bounds`") != std::string::npos);
  CHECK(notARunReport(json{{"x", 1}}).value().find("no \"command\"") != std::string::npos);
  CHECK(notARunReport(json{{"command", "run"}}).value().find("no \"verdict\"") != std::string::npos);
}

TEST_CASE("html: with many scenarios the file's and the worst few are plotted, all are listed", "[report][html]") {
  // A synthetic report: 12 sample scenarios, one failing under CED, two losing droop.
  json report = withSeries();
  const json file_scenario = report["scenarios"][0];
  report["scenarios"] = json::array();
  for (int i = 0; i < 12; ++i) {
    json s = file_scenario;
    s["name"] = "sample " + std::to_string(i + 1);
    s["origin"] = "sample";
    s["droop"]["synchronized"] = (i != 4 && i != 9);
    s["ced"]["lines"][0]["max_abs_flow"] = 0.1 * i;  // loading rises with i
    if (i == 7) s["ced"]["synchronized"] = false;
    report["scenarios"].push_back(std::move(s));
  }
  const std::string html = htmlReport(report, HtmlReportOptions{4, 12});
  CHECK(count(html, "<section class=\"scenario\"") == 4);
  CHECK(html.find("id=\"scenario-7\"") != std::string::npos);  // fails under CED
  CHECK(html.find(">fails under CED<") != std::string::npos);
  CHECK(count(section(html, "scenarios"), "<tr><td class=\"num\">") == 12);  // every scenario listed
}

TEST_CASE("html: runs extended past their duration are counted and each says where it ended", "[report][html]") {
  // Generated runs of 3 s on the six-bus radial network are still settling there (2 s after their step).
  const Network network = loadNetwork(cedplan::testing::sourcePath("examples/six_bus_radial.yaml"));
  MainJobOptions options;
  options.verification.samples = 2;
  options.verification.duration = 3.0;
  options.verification.simulation.series = true;
  options.verification.simulation.series_samples = 100;
  const MainJob job = runMainJob(network, options);
  REQUIRE(job.verification.extended_runs > 0);
  const json report = runReport(network, options.design, job, true);
  const std::string html = htmlReport(report);
  CHECK(count(html, std::to_string(job.verification.extended_runs) + " runs were still settling at the end and extended") == 1);
  CHECK(count(html, "still settling at its nominal end (t = 3 s): extended to t = ") > 0);
}
