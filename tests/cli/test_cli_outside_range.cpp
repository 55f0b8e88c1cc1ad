// Scenario inputs outside the declared range (SPEC §3): refused by every command that loads the
// file (exit 2, located), or run with --allow-outside-range, marked, and left out of the verdict;
// and a step at t = 0 applied from the initial steady state.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::ScratchDir;
using cedplan::testing::sourcePath;
using nlohmann::json;

namespace {

// The bad corpus base (tests/data/bad): bus 1 P_Ref in [0, 1], P0_L in [0, 1]; bus 2 P_Ref in
// [-1, 1], P0_L in [0, 2]; bus 3 a network bus, P_Ref in [0, 0], P0_L in [0, 1]. Line 13 is the
// initial inputs, line 15 the step at t = 1 s.
const std::string kBase = R"(cedplan: 1
name: range
buses:
  - {id: 1, kind: inverter, R: 0.3, D_load: 0.001, pg_min: 0.0, pg_max: 1.0, pl_max: 1.0}
  - {id: 2, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 2.0}
  - {id: 3, kind: network, D_load: 0.01, pl_max: 1.0}
lines:
  - {from: 1, to: 2, B: 2.0, pmax: 1.5}
  - {from: 2, to: 3, B: 2.0, pmax: 1.5}
scenarios:
  - name: step
    duration: 10.0
)";

std::string network(const std::string& initial, const std::string& step) {
  return kBase + "    initial: " + initial + "\n    steps:\n      - " + step + "\n";
}

json parsed(const std::string& text) {
  INFO(text);
  REQUIRE_NOTHROW(json::parse(text));
  return json::parse(text);
}

// A network of star6 (no CED needed, verdict valid) with one scenario outside the range: P_Ref
// = 2.4 at bus 2 (range [-1, 1]) feeding 2.4 of load at bus 1: line 1-2 then carries 2.4 > pmax 2
// (an equilibrium exists: C = 2.5), a failure under the configuration if it were judged.
std::string starBeyond() {
  return cedplan::testing::readFileBytes(sourcePath("examples/star6.yaml")) + R"(scenarios:
  - name: beyond
    duration: 20.0
    initial: {pref: {2: 2.4}, pload: {1: 2.4}}
)";
}

}  // namespace

TEST_CASE("validate refuses a set-point or load outside its range, initial or in a step: located, exit 2",
          "[cli][range]") {
  const ScratchDir dir("range");
  struct Case {
    std::string initial, step;
    int line, column;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"{pref: {1: 1.8}}", "{at: 1.0, pload: {3: 1.0}}", 13, 25,
       "error: scenario 'step': initial pref of bus '1' = 1.8 lies outside its range [0, 1] (key "
       "'scenarios[0].initial.pref.1'): pg_min <= pref <= pg_max at the bus"},
      {"{pref: {2: -1.5}}", "{at: 1.0, pload: {3: 1.0}}", 13, 25,
       "error: scenario 'step': initial pref of bus '2' = -1.5 lies outside its range [-1, 1]"},
      {"{pload: {3: 1.25}}", "{at: 1.0, pload: {3: 1.0}}", 13, 26,
       "error: scenario 'step': initial pload of bus '3' = 1.25 lies outside its range [0, 1] (key "
       "'scenarios[0].initial.pload.3'): 0 <= pload <= pl_max at the bus"},
      {"{pload: {3: -0.5}}", "{at: 1.0, pload: {3: 1.0}}", 13, 26,
       "error: scenario 'step': initial pload of bus '3' = -0.5 lies outside its range [0, 1]"},
      {"{pref: {1: 0.5}}", "{at: 1.0, pref: {1: 1.25}}", 15, 29,
       "error: scenario 'step': pref of bus '1' = 1.25 at step 1 (t = 1 s) lies outside its range [0, 1] "
       "(key "
       "'scenarios[0].steps[0].pref.1')"},
      {"{pref: {1: 0.5}}", "{at: 1.0, pref: {2: -1.01}}", 15, 29,
       "error: scenario 'step': pref of bus '2' = -1.01 at step 1 (t = 1 s) lies outside its range [-1, 1]"},
      {"{pref: {1: 0.5}}", "{at: 1.0, pload: {2: 2.5}}", 15, 30,
       "error: scenario 'step': pload of bus '2' = 2.5 at step 1 (t = 1 s) lies outside its range [0, 2] "
       "(key "
       "'scenarios[0].steps[0].pload.2')"},
      {"{pref: {1: 0.5}}", "{at: 1.0, pload: {1: -0.25}}", 15, 30,
       "error: scenario 'step': pload of bus '1' = -0.25 at step 1 (t = 1 s) lies outside its range [0, 1]"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const std::string path = dir.write("case" + std::to_string(i) + ".yaml", network(c.initial, c.step));
    const CliResult r = runCli({"validate", path});
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    const std::string located = path + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ";
    CHECK(r.err.rfind(located + c.message, 0) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one problem, one line
  }
}

TEST_CASE("every command that loads the network refuses it the same way (exit 2, same message)",
          "[cli][range]") {
  const ScratchDir dir("range-commands");
  const std::string path = dir.write("net.yaml", network("{pref: {1: 1.8}}", "{at: 1.0, pload: {3: 1.0}}"));
  const std::string message =
      path +
      ":13:25: error: scenario 'step': initial pref of bus '1' = 1.8 lies outside its "
      "range [0, 1] (key 'scenarios[0].initial.pref.1')";
  const std::vector<std::vector<std::string>> commands = {
      {"validate", path},
      {"bounds", path},
      {"search", path},
      {"cuts", path, "--pref", "1=0.5"},
      {"design", path},
      {"simulate", path, "--droop-only", "--scenario", "step"},
      {"run", path, "--samples", "0"},
  };
  for (const std::vector<std::string>& command : commands) {
    const CliResult r = runCli(command);
    INFO(command.front() << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(message) != std::string::npos);
  }
  // batch: the file's row is invalid_input with the same message.
  const std::string out = dir / "out.jsonl";
  const CliResult batch = runCli({"batch", path, "-o", out});
  INFO(batch.err);
  REQUIRE(batch.exit_code == 0);
  const std::string rows = cedplan::testing::readFileBytes(out);
  const json row = parsed(rows.substr(rows.find('\n') + 1));
  CHECK(row["status"] == "invalid_input");
  CHECK(row["exit_code"] == 2);
  REQUIRE(row["errors"].size() == 1);
  CHECK(row["errors"][0].get<std::string>().rfind(message, 0) == 0);
  // With --allow-outside-range the network is designed (batch does not simulate scenarios), the
  // row carries the warning, and the header records the flag.
  const std::string allowed = dir / "allowed.jsonl";
  const CliResult again = runCli({"batch", path, "-o", allowed, "--allow-outside-range"});
  INFO(again.err);
  REQUIRE(again.exit_code == 0);
  const std::string text = cedplan::testing::readFileBytes(allowed);
  const json header = parsed(text.substr(0, text.find('\n')));
  CHECK(header["options"]["allow_outside_range"] == true);
  const json designed = parsed(text.substr(text.find('\n') + 1));
  CHECK(designed["status"] == "ok");
  REQUIRE(designed["warnings"].size() == 1);
  CHECK(designed["warnings"][0].get<std::string>().find(":13:25: warning: scenario 'step'") !=
        std::string::npos);
  CHECK(parsed(rows.substr(0, rows.find('\n')))["options"].contains("allow_outside_range") == false);
}

TEST_CASE("values exactly at the bounds of the range validate", "[cli][range]") {
  const ScratchDir dir("range-bounds");
  const std::string path =
      dir.write("net.yaml", network("{pref: {1: 0.0, 2: -1.0, 3: 0.0}, pload: {1: 1.0, 3: 0}}",
                                    "{at: 1.0, pref: {1: 1.0, 2: 1.0}, pload: {2: 2.0}}"));
  const CliResult r = runCli({"validate", path});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(r.out == path + ": ok (3 buses, 2 lines, 1 scenarios)\n");
}

TEST_CASE("with --allow-outside-range, a located warning instead of the error, before or after the command",
          "[cli][range]") {
  const ScratchDir dir("range-allow");
  const std::string path = dir.write("net.yaml", network("{pref: {1: 1.8}}", "{at: 1.0, pload: {3: 1.0}}"));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--allow-outside-range", "validate", path},
        std::vector<std::string>{"validate", path, "--allow-outside-range"}}) {
    const CliResult r = runCli(args);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out ==
          path + ": ok (3 buses, 2 lines, 1 scenarios, 1 outside the range (--allow-outside-range))\n");
    CHECK(r.err ==
          path +
              ":13:25: warning: scenario 'step': initial pref of bus '1' = 1.8 lies outside its range "
              "[0, 1] (key 'scenarios[0].initial.pref.1'): pg_min <= pref <= pg_max at the bus (the "
              "expected operating range, SPEC §3); run anyway (--allow-outside-range): the scenario is "
              "marked outside_range in the reports\n");
  }
}

TEST_CASE("with --allow-outside-range, simulate runs the scenario and marks it", "[cli][range]") {
  const ScratchDir dir("range-simulate");
  const std::string path = dir.write("net.yaml", network("{pref: {1: 0.5}, pload: {2: 0.5}}",
                                                         "{at: 1.0, pref: {1: 1.25}, pload: {2: 1.25}}"));
  const CliResult r =
      runCli({"simulate", path, "--droop-only", "--scenario", "step", "--allow-outside-range"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("warning: scenario 'step': pref of bus '1' = 1.25 at step 1 (t = 1 s)") !=
        std::string::npos);
  const json doc = parsed(r.out);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc["outside_range"] == true);
  REQUIRE(doc["inputs_outside_range"].size() == 1);
  const json& x = doc["inputs_outside_range"][0];
  CHECK(x["step"] == 0);
  CHECK(x["at"] == 1.0);
  CHECK(x["input"] == "pref");
  CHECK(x["bus"] == "1");
  CHECK(x["value"] == 1.25);
  CHECK(x["range"] == json::array({0.0, 1.0}));
  CHECK(x["named"] == true);
  // Run as written: no infinite bus, so the network settles at Delta omega_COM =
  // (sum P_Ref - sum P0_L) / sum D = (1.25 - 1.25) / sum D = 0, and bus 1's Theorem 6.2 share is
  // P_F = P_Ref - Delta omega_COM / R = 1.25; 9 s after the step (some 5 time constants D/B ~ 1.7 s)
  // its P_G is within 1e-3 of it.
  CHECK(doc["status"] == "ok");
  CHECK(doc["delta_omega_com"]["predicted"].get<double>() == Approx(0.0).margin(1e-12));
  CHECK(doc["buses"][0]["p_f"].get<double>() == Approx(1.25).margin(1e-12));
  CHECK(doc["buses"][0]["final_pg"].get<double>() == Approx(1.25).margin(1e-3));
  // A scenario inside the range is not marked.
  const std::string inside =
      dir.write("inside.yaml", network("{pref: {1: 0.5}, pload: {2: 0.5}}", "{at: 1.0}"));
  const json plain = parsed(runCli({"simulate", inside, "--droop-only", "--scenario", "step"}).out);
  CHECK_FALSE(plain.contains("outside_range"));
  CHECK_FALSE(plain.contains("inputs_outside_range"));
}

TEST_CASE("with --allow-outside-range, run reports the scenario, marked, and leaves it out of the verdict",
          "[cli][range]") {
  const ScratchDir dir("range-run");
  const std::string path = dir.write("star.yaml", starBeyond());
  const std::string report = dir / "report.json";
  const CliResult r = runCli({"run", path, "--allow-outside-range", "--samples", "2", "-o", report});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json doc = parsed(cedplan::testing::readFileBytes(report));
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  // star6 needs no CED inverter and every scenario inside the range holds: the verdict stays valid.
  CHECK(doc["verdict"]["status"] == "valid");
  CHECK(doc["verdict"]["ced_failures"] == 0);
  CHECK(doc["verdict"]["outside_range"] == 1);
  CHECK(doc["verdict"]["reasons"].empty());
  CHECK(doc["verdict"]["outside_range_note"].get<std::string>().find(
            "1 scenario of the file ('beyond') sets inputs outside the declared range") == 0);
  CHECK(doc["verdict"]["worst_line_loading"]["scenario"] != "beyond");
  const json* beyond = nullptr;
  for (const json& s : doc["scenarios"])
    if (s["name"] == "beyond") beyond = &s;
  REQUIRE(beyond != nullptr);
  CHECK((*beyond)["outside_range"] == true);
  REQUIRE((*beyond)["inputs_outside_range"].size() == 1);
  CHECK((*beyond)["inputs_outside_range"][0]["step"].is_null());
  CHECK((*beyond)["inputs_outside_range"][0]["value"] == 2.4);
  CHECK((*beyond)["inputs_outside_range"][0]["range"] == json::array({-1.0, 1.0}));
  // It was run as written, and failed: line 1-2 carries the 2.4 p.u. of bus 2 (Delta omega_COM =
  // (2.4 - 2.4) / sum D = 0, so bus 2 supplies all of it) beyond its pmax 2.
  const json& line12 = (*beyond)["ced"]["lines"][0];
  CHECK(line12["id"] == "1-2");
  CHECK(line12["max_abs_flow"].get<double>() == Approx(2.4).margin(1e-6));
  CHECK(line12["violated"] == true);
  for (const json& row : doc["line_loading"]) CHECK(row["ced_scenario"] != "beyond");
  CHECK(r.err.find("held 12 of the 12 scenarios inside the range") != std::string::npos);
  CHECK(r.err.find("verdict: valid") != std::string::npos);
  // The report command accepts it as consistent.
  const CliResult html = runCli({"report", report, "-o", dir / "report.html"});
  INFO(html.err);
  CHECK(html.exit_code == 0);
  CHECK(cedplan::testing::readFileBytes(dir / "report.html").find("scenarios outside the declared range") !=
        std::string::npos);
}

TEST_CASE("a step at t = 0 is applied from the steady state of the initial inputs", "[cli][range]") {
  // Inverter a (R = 0.5, D_a = 2) tied to an infinite bus by B = 2: steady states have
  // 2 sin(delta_a) = P_Ref,a and P_G,a = P_Ref,a. Initial 0.2, stepped to 0.6 at t = 0.
  const ScratchDir dir("range-step0");
  const std::string path = dir.write("tie.yaml", R"(cedplan: 1
buses:
  - {id: a, kind: inverter, R: 0.5, pg_min: -1, pg_max: 1, pl_max: 1}
  - {id: g, kind: infinite}
lines:
  - {from: a, to: g, B: 2, pmax: 1}
scenarios:
  - name: s
    duration: 30
    initial: {pref: {a: 0.2}}
    steps:
      - {at: 0, pref: {a: 0.6}}
)");
  const CliResult r =
      runCli({"simulate", path, "--droop-only", "--scenario", "s", "--series", "--series-samples", "31"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json doc = parsed(r.out);
  CHECK(doc["series"]["p_line"][0][0].get<double>() ==
        Approx(0.2).margin(1e-8));  // t = 0: the initial steady state
  CHECK(doc["lines"][0]["final_flow"].get<double>() == Approx(0.6).margin(1e-6));
  CHECK(doc["buses"][0]["final_pg"].get<double>() == Approx(0.6).margin(1e-6));
  // cuts: the initial inputs and the inputs after the step are two pieces at t = 0.
  const json cuts = parsed(runCli({"cuts", path, "--scenario", "s"}).out);
  REQUIRE(cuts["pieces"].size() == 2);
  CHECK(cuts["pieces"][0]["at"] == 0.0);
  CHECK(cuts["pieces"][1]["at"] == 0.0);
}
