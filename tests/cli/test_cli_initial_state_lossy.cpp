// `simulate`, `run` and `cuts` on a scenario with a given initial state and on a lossy network,
// as a user runs them: the report fields, their schemas, and what the verdict says.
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

const std::string kChapter3 = sourcePath("tests/data/scenarios/six_bus_meshed_ch3.yaml");
const std::string kLossy = sourcePath("tests/data/scenarios/grid_tied3_lossy.yaml");

json parse(const CliResult& r) {
  INFO("stderr: " << r.err);
  REQUIRE_NOTHROW(json::parse(r.out));
  return json::parse(r.out);
}

const json& lineRow(const json& lines, const std::string& id) {
  for (const json& l : lines)
    if (l["id"] == id) return l;
  FAIL("no line " << id);
  throw;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cedplan-init-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace

TEST_CASE("simulate from a given state: the report says so, the slip and the re-locking", "[cli][initial_state]") {
  const CliResult r = runCli({"simulate", kChapter3, "--droop-only", "--scenario", "sim-3.3"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc["start"] == "given_state");
  CHECK(doc["synchronization"] == "resynchronized");
  CHECK(doc["synchronized"] == false);
  CHECK(doc["phase_slip"]["resynchronized"] == true);
  CHECK(doc["phase_slip"]["lines"] == json::array({"5-4", "6-4"}));
  CHECK(doc["phase_slip"]["groups"] == json::array({json::array({"1", "2", "4"}), json::array({"3", "5", "6"})}));
  CHECK(lineRow(doc["lines"], "5-4")["turns"] == 1);
  CHECK(lineRow(doc["lines"], "4-1")["turns"] == 0);
}

TEST_CASE("simulate from the steady state says steady_state", "[cli][initial_state]") {
  const CliResult r = runCli({"simulate", kChapter3, "--droop-only", "--scenario", "sim-3.1"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(doc["start"] == "steady_state");
  CHECK(doc["synchronization"] == "synchronized");
}

TEST_CASE("validate: an initial state without every bus is a located error", "[cli][initial_state]") {
  const CliResult r = runCli({"validate", sourcePath("tests/data/bad/initial_state_missing_bus.yaml")});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("initial_state_missing_bus.yaml:17:"));
  CHECK_THAT(r.err, Catch::Contains("gives no angle for bus '3'"));
  CHECK_THAT(r.err, Catch::Contains("scenarios[0].initial.state.angles"));
}

TEST_CASE("simulate: given frequencies the angles cannot have are refused, exit 2", "[cli][initial_state]") {
  std::ifstream in(kChapter3);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const std::string angles = "angles: {1: 0.0, 2: 0.0, 3: 3.0, 4: 0.0, 5: 3.0, 6: 3.0}";
  const auto at = text.find(angles);
  REQUIRE(at != std::string::npos);
  text.insert(at + angles.size(), "\n        frequencies: {5: 0.0}");
  const std::string file = tempPath("frequencies.yaml");
  std::ofstream(file) << text;
  const CliResult r = runCli({"simulate", file, "--droop-only", "--scenario", "sim-3.3"});
  CHECK(r.exit_code == 2);
  // eq. (7) at bus 5: (0 - (sin(3 - 3) 2.5 + sin(3 - 0) 1 + sin(3 - 3) 3)) / 1.0 = -sin(3) = -0.14112
  CHECK_THAT(r.err, Catch::Contains("initial.state.frequencies.5 = 0 rad/s"));
  CHECK_THAT(r.err, Catch::Contains("-0.1411200081"));
  std::filesystem::remove(file);
}

TEST_CASE("simulate on lossy lines: both ends, the series both ends, the lossy note", "[cli][lossy]") {
  const CliResult r =
      runCli({"simulate", kLossy, "--droop-only", "--scenario", "table-6.6", "--series", "--series-samples", "20"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc.contains("lossy_note"));
  const json& feeder = lineRow(doc["lines"], "1-2");
  CHECK(feeder["limit_at"] == "both");
  // Bus 1 sends 1 p.u. toward bus 2 from 5 s on: the sending end carries the loss more.
  CHECK(feeder["max_abs_flow_from"].get<double>() > feeder["max_abs_flow_to"].get<double>());
  CHECK(feeder["max_abs_flow"] == feeder["max_abs_flow_from"]);
  CHECK(feeder["final_flow"] == feeder["final_flow_from"]);
  REQUIRE(doc["series"]["p_line_to"].size() == doc["series"]["p_line"].size());
  CHECK(doc["series"]["p_line_to"].size() == 20);
}

TEST_CASE("cuts on a lossy file makes no exact claim and says why", "[cli][lossy]") {
  const CliResult r = runCli({"cuts", kLossy, "--scenario", "table-6.6"});
  REQUIRE(r.exit_code == 0);
  const json doc = parse(r);
  CHECK(schemaViolations(doc, "cuts.schema.json").empty());
  CHECK(doc["exact"] == false);
  CHECK(doc.contains("lossy_note"));
}

TEST_CASE("run on a lossy file: the verdict says the guarantees are for the lossless model", "[cli][lossy]") {
  const std::string report = tempPath("lossy-run.json");
  const std::string html = tempPath("lossy-run.html");
  const CliResult r = runCli({"run", kLossy, "--samples", "2", "-o", report, "--html", html});
  INFO("stderr: " << r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  std::ifstream in(report);
  const json doc = json::parse(in);
  const std::vector<std::string> violations = schemaViolations(doc, "run.schema.json");
  for (const std::string& v : violations) UNSCOPED_INFO(v);
  CHECK(violations.empty());
  REQUIRE(doc["verdict"].contains("lossy_note"));
  CHECK_THAT(doc["verdict"]["lossy_note"].get<std::string>(), Catch::Contains("lossless model"));
  CHECK_THAT(doc["verdict"]["lossy_note"].get<std::string>(), Catch::Contains("simulation evidence"));
  CHECK_THAT(r.err, Catch::Contains("lossy lines:"));
  std::ifstream page(html);
  const std::string text((std::istreambuf_iterator<char>(page)), {});
  CHECK_THAT(text, Catch::Contains("simulation evidence, not a guarantee"));
  CHECK_THAT(text, Catch::Contains("Line flows P (from end; lossy lines)"));
  std::filesystem::remove(report);
  std::filesystem::remove(html);
}

TEST_CASE("run honours a given initial state: the file's scenarios start there, schema-valid", "[cli][initial_state]") {
  const std::string report = tempPath("ch3-run.json");
  const std::string html = tempPath("ch3-run.html");
  const CliResult r = runCli({"run", kChapter3, "--samples", "2", "-o", report, "--html", html});
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 1);  // the meshed network admits no deployable design: plain droop is audited
  std::ifstream in(report);
  const json doc = json::parse(in);
  const std::vector<std::string> violations = schemaViolations(doc, "run.schema.json");
  for (const std::string& v : violations) UNSCOPED_INFO(v);
  CHECK(violations.empty());
  bool seen = false;
  for (const json& s : doc["scenarios"]) {
    if (s["name"] != "sim-3.4") continue;
    seen = true;
    CHECK(s["droop"]["start"] == "given_state");
    CHECK(s["droop"]["synchronization"] == "resynchronized");
    CHECK(s["theorem_3_1"]["exact"] == false);
  }
  CHECK(seen);
  std::ifstream page(html);
  const std::string text((std::istreambuf_iterator<char>(page)), {});
  CHECK_THAT(text, Catch::Contains("started from the scenario's given initial state"));
  CHECK_THAT(text, Catch::Contains("resynchronized after it"));
  std::filesystem::remove(report);
  std::filesystem::remove(html);
}
