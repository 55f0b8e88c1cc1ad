// `cedplan simulate` and `cedplan run` as a user runs them.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::sourcePath;
using nlohmann::json;

namespace {

const std::string kGrid = sourcePath("examples/grid_tied3.yaml");

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cedplan-sim-" + std::to_string(::getpid()) + "-" + name)).string();
}

json parse(const CliResult& r) {
  INFO("stderr: " << r.err);
  REQUIRE_NOTHROW(json::parse(r.out));
  return json::parse(r.out);
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

const json& byId(const json& rows, const std::string& key, const std::string& id) {
  for (const json& r : rows)
    if (r[key] == id) return r;
  FAIL("no row " << id);
  return rows[0];
}

}  // namespace

TEST_CASE("simulate: the designed grid-tied configuration holds the tie line and synchronizes at 0", "[cli][simulate]") {
  const std::string cfg = tempPath("cfg.json");
  // gamma_max 1.1*19/3.5; --epsilon fixes the ramp (no search over the candidates)
  REQUIRE(runCli({"design", kGrid, "--method", "faithful", "--epsilon", "0.2", "-o", cfg}).exit_code == 0);
  const CliResult r = runCli({"simulate", kGrid, "--config", cfg, "--scenario", "table-6.6"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc["control"] == "ced");
  CHECK(doc["status"] == "ok");
  CHECK(doc["synchronized"] == true);
  for (const json& b : doc["buses"]) CHECK(std::abs(b["final_delta_omega"].get<double>()) < 1e-6);
  const json& tie = byId(doc["lines"], "id", "2-4");
  CHECK(tie["max_abs_flow"].get<double>() <= 3.5 * 1.001);
  CHECK(tie["violated"] == false);
  // With epsilon = 0.2 the line settles at 2.9018 (gamma(x) x = 5 on the ramp; test_ced_rating).
  CHECK(std::abs(tie["final_flow"].get<double>()) == Approx(2.9018).margin(1e-3));
  std::filesystem::remove(cfg);
}

TEST_CASE("simulate --droop-only: plain droop slips on the tie line after the last load step", "[cli][simulate]") {
  const CliResult r = runCli({"simulate", kGrid, "--droop-only", "--scenario", "table-6.6", "--series",
                              "--series-samples", "50"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc["control"] == "droop");
  CHECK(doc["synchronized"] == false);
  CHECK(doc["phase_slip"]["detected"] == true);
  CHECK(doc["phase_slip"]["time"].get<double>() > 25.0);
  CHECK(doc["phase_slip"]["lines"] == json::array({"2-4"}));
  CHECK(doc["phase_slip"]["groups"] == json::array({json::array({"1", "2", "3"}), json::array({"4"})}));
  CHECK(doc["series"]["t"].size() == 50);
  CHECK(doc["series"]["p_line"].size() == 50);
  CHECK(doc["series"]["p_line"][0].size() == 3);
  CHECK(doc["series"]["delta_omega"][0].size() == 4);
}

TEST_CASE("simulate and run usage errors exit 2 with a message", "[cli][simulate]") {
  const std::string bad_json = tempPath("bad.json");
  std::ofstream(bad_json) << "{\n  \"command\": \"design\",\n  \"ced\": [,]\n}\n";
  const std::string foreign = tempPath("foreign.json");
  std::ofstream(foreign) << R"({"command": "design", "valid": true, "ced": [{"bus": "9", "line": "2-4", "gamma_max": 2, "epsilon": 0.2}]})";
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases{
      {{"simulate", kGrid, "--scenario", "table-6.6"}, "exactly one of --config"},
      {{"simulate", kGrid, "--droop-only", "--config", bad_json, "--scenario", "table-6.6"}, "exactly one of"},
      {{"simulate", kGrid, "--droop-only", "--scenario", "nope"}, "no scenario named 'nope'"},
      {{"simulate", kGrid, "--config", bad_json, "--scenario", "table-6.6"}, bad_json + ":3:"},
      {{"simulate", kGrid, "--config", foreign, "--scenario", "table-6.6"}, "unknown bus \"9\""},
      {{"simulate", kGrid, "--droop-only", "--scenario", "table-6.6", "--rtol", "-1"}, "rtol"},
      {{"run", kGrid, "--duration", "0.5"}, "duration"},
  };
  for (const Case& c : cases) {
    const CliResult r = runCli(c.args);
    INFO(c.args[0] << " " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(c.message));
  }
  std::filesystem::remove(bad_json);
  std::filesystem::remove(foreign);
}

TEST_CASE("run: report with verdict, rating-aware configuration and every scenario, schema-valid", "[cli][run]") {
  const std::string report = tempPath("report.json");
  const CliResult r = runCli({"run", kGrid, "-o", report, "--samples", "5"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);  // a configuration exists; its CED inverter needs a larger rating
  CHECK_THAT(r.err, Catch::Contains("verdict: needs_larger_ced_rating"));
  const json doc = readJson(report);
  const auto violations = schemaViolations(doc, "run.schema.json");
  for (const auto& v : violations) INFO(v);
  CHECK(violations.empty());
  CHECK(doc["verdict"]["status"] == "needs_larger_ced_rating");
  CHECK(doc["verdict"]["ced_failures"] == 0);
  CHECK(doc["verdict"]["scenarios"] == 1 + 6 + 5 + 2);  // the file's, stress, samples, the CED inverter's duty corners
  REQUIRE(doc["configuration"].size() == 1);
  CHECK(doc["configuration"][0]["bus"] == "2");
  CHECK(doc["configuration"][0].contains("epsilon_reason"));
  // The report's configuration can be simulated again.
  const CliResult again = runCli({"simulate", kGrid, "--config", report, "--scenario", "table-6.6"});
  CHECK(again.exit_code == 0);
  CHECK(parse(again)["synchronized"] == true);
  std::filesystem::remove(report);
}

TEST_CASE("run: no valid configuration exits 1", "[cli][run]") {
  const CliResult r = runCli({"run", sourcePath("examples/six_bus_meshed.yaml"), "--samples", "2", "-o",
                              tempPath("meshed.json")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("verdict: invalid"));
  std::filesystem::remove(tempPath("meshed.json"));
}

TEST_CASE("run: line_loading per line under CED and plain droop, droop_overloads, and the same table as CSV",
          "[cli][run][issue11]") {
  const std::string report = tempPath("loading.json");
  const std::string csv = tempPath("loading.csv");
  // --detail full: every scenario's per-line results, to recompute the table from.
  const CliResult r = runCli({"run", sourcePath("examples/six_bus_radial.yaml"), "--samples", "5", "--detail", "full",
                              "-o", report, "--csv", csv});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json doc = readJson(report);
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  const json& rows = doc["line_loading"];
  REQUIRE(rows.size() == 5);
  // Each row is the maximum over the scenarios' own per-line results (recomputed here).
  std::size_t overloads = 0;
  for (const json& s : doc["scenarios"]) {
    bool over = false;
    for (const json& line : s["droop"]["lines"])
      over = over || line["max_abs_flow"].get<double>() > line["pmax"].get<double>() * 1.001;
    if (over && s["droop"]["synchronized"] == true) ++overloads;
  }
  CHECK(doc["verdict"]["droop_overloads"] == overloads);
  for (std::size_t l = 0; l < rows.size(); ++l) {
    double ced = 0.0, droop = 0.0;
    for (const json& s : doc["scenarios"]) {
      const json& cl = s["ced"]["lines"][l];
      const json& dl = s["droop"]["lines"][l];
      ced = std::max(ced, cl["max_abs_flow"].get<double>() / cl["pmax"].get<double>());
      droop = std::max(droop, dl["max_abs_flow"].get<double>() / dl["pmax"].get<double>());
    }
    CHECK(rows[l]["ced_max_loading"].get<double>() == Approx(ced).epsilon(1e-12));
    CHECK(rows[l]["droop_max_loading"].get<double>() == Approx(droop).epsilon(1e-12));
  }
  // CED keeps every line within pmax; plain droop does not (line 3-4 in the file's scenario).
  for (const json& row : rows) CHECK(row["ced_max_loading"].get<double>() <= 1.001);
  CHECK(rows[2]["line"] == "3-4");
  CHECK(rows[2]["droop_max_loading"].get<double>() > 1.0);
  CHECK_THAT(r.err, Catch::Contains("plain droop overloaded a line in " + std::to_string(overloads) + " of them"));
  // The CSV: a header and one row per line, the same numbers.
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  CHECK(header == "line,ced_max_loading,ced_scenario,droop_max_loading,droop_scenario\r");
  std::size_t n = 0;
  while (std::getline(in, line)) {
    REQUIRE(n < rows.size());
    CHECK(line.rfind(rows[n]["line"].get<std::string>() + ",", 0) == 0);
    ++n;
  }
  CHECK(n == rows.size());
  std::filesystem::remove(report);
  std::filesystem::remove(csv);
}

TEST_CASE("run --duration too short: the runs still settling are extended, and --no-extend judges them as they stand",
          "[cli][run][extension]") {
  // Six-bus radial, generated runs of 3 s: 2 s after the step, half the slowest time constant
  // (docs/verification.md, Durations and the extension).
  const std::string six = sourcePath("examples/six_bus_radial.yaml");
  const std::string report = tempPath("extended.json");
  const CliResult r = runCli({"run", six, "--duration", "3", "--samples", "4", "-o", report});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("still settling at the end of their scenario and went on from there"));
  CHECK_THAT(r.err, Catch::Contains("verdict: needs_larger_ced_rating"));
  const json doc = readJson(report);
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  CHECK(doc["verdict"]["ced_failures"] == 0);
  CHECK(doc["verdict"]["theorem_3_1_mismatches"] == 0);
  std::size_t extended = 0;
  for (const json& s : doc["scenarios"])
    for (const char* control : {"ced", "droop"}) {
      const json& run = s[control];
      if (!run["extended_to"].is_number()) continue;
      ++extended;
      CHECK(run["end_time"] == run["extended_to"]);
      CHECK(run["extended_to"].get<double>() > run["nominal_duration"].get<double>());
      CHECK(run["extended_to"].get<double>() <= run["extension_cap"].get<double>());
      CHECK(run["extension_cap"].get<double>() == Approx(603.0).epsilon(1e-15));  // max(4 x 3, 3 + 600)
    }
  CHECK(extended > 0);
  CHECK(doc["extended_runs"] == extended);

  const CliResult fixed = runCli({"run", six, "--duration", "3", "--samples", "4", "--no-extend", "-o", report});
  CHECK(fixed.exit_code == 1);  // judged at 3 s, CED runs "did not synchronize"
  const json fixed_doc = readJson(report);
  CHECK(fixed_doc["extended_runs"] == 0);
  CHECK(fixed_doc["verdict"]["ced_failures"].get<int>() > 0);
  for (const json& s : fixed_doc["scenarios"]) CHECK(s["ced"]["extension_outcome"] == "off");
  std::filesystem::remove(report);
}

TEST_CASE("simulate: a run that settled within its scenario reports its nominal duration and no extension",
          "[cli][simulate][extension]") {
  const CliResult r = runCli({"simulate", kGrid, "--droop-only", "--scenario", "table-6.6"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc["nominal_duration"] == 35.0);
  CHECK(doc["extended_to"].is_null());
  CHECK(doc["extension_cap"] == 635.0);
  CHECK(doc["extension_outcome"] == "not_needed");  // it slipped within its 35 s
  CHECK(doc["end_time"] == 35.0);
}
