// The cedplan binary as a user runs it: outputs, exit codes (SPEC §11) and error messages.
#include <catch2/catch.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>
#include <utility>

#include <nlohmann/json.hpp>

#include "support/scratch_files.hpp"
#include "support/json_schema.hpp"
#include "support/run_cli.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::sourcePath;
using nlohmann::json;

namespace {

const std::string kRadial = sourcePath("examples/six_bus_radial.yaml");

json parsedOutput(const CliResult& r) {
  INFO("stderr: " << r.err);
  REQUIRE_NOTHROW(json::parse(r.out));
  return json::parse(r.out);
}

const json& lineById(const json& lines, const std::string& id) {
  for (const json& l : lines)
    if (l["id"] == id) return l;
  FAIL("no line " << id);
  return lines[0];
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cedplan-cli-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace

TEST_CASE("cedplan bounds prints Table 5.2 for the six-bus radial example", "[cli]") {
  const CliResult r = runCli({"bounds", kRadial, "--method", "faithful"});  // the dissertation's recursion
  REQUIRE(r.exit_code == 0);
  const json doc = parsedOutput(r);
  CHECK(schemaViolations(doc, "bounds.schema.json").empty());
  CHECK(doc["satisficing"] == false);
  const json& l34 = lineById(doc["lines"], "3-4");
  CHECK(l34["ub_sourcing"].get<double>() == Approx(3.0).epsilon(1e-12));
  CHECK(l34["ub_sinking"].get<double>() == Approx(7.0).epsilon(1e-12));
  CHECK(l34["lb_sourcing"].get<double>() == Approx(-3.0).epsilon(1e-12));
  CHECK(l34["lb_sinking"].get<double>() == Approx(-7.0).epsilon(1e-12));
  CHECK(l34["ok"] == false);
  const json& l45 = lineById(doc["lines"], "4-5");
  CHECK(l45["ub_sourcing"].get<double>() == Approx(5.0).epsilon(1e-12));
  CHECK(l45["lb_sinking"].get<double>() == Approx(-13.0).epsilon(1e-12));
  CHECK(l45["ok"] == true);
}

TEST_CASE("cedplan bounds --key 3-4 prints Table 5.3", "[cli]") {
  const CliResult r = runCli({"bounds", kRadial, "--key", "3-4", "--method", "faithful"});
  REQUIRE(r.exit_code == 0);
  const json doc = parsedOutput(r);
  CHECK(doc["satisficing"] == true);
  CHECK(doc["key_lines"] == json::array({"3-4"}));
  const json& l13 = lineById(doc["lines"], "1-3");
  CHECK(l13["ub_sinking"].get<double>() == Approx(7.0).epsilon(1e-12));
  CHECK(l13["lb_sourcing"].get<double>() == Approx(-3.0).epsilon(1e-12));
}

TEST_CASE("cedplan search finds 16 satisficing sets and the unique minimal {3-4}", "[cli]") {
  const CliResult r = runCli({"search", kRadial});
  REQUIRE(r.exit_code == 0);
  const json doc = parsedOutput(r);
  CHECK(schemaViolations(doc, "search.schema.json").empty());
  CHECK(doc["complete"] == true);
  CHECK(doc["satisficing"].size() == 16);
  CHECK(doc["minimal"] == json::array({json::array({"3-4"})}));
  CHECK(doc["irreducible"] == json::array({json::array({"3-4"})}));
  CHECK(doc["minimum_size"] == 1);
}

TEST_CASE("cedplan cuts finds the SPEC's cut {1,2,3}: 1.75 > 1.5", "[cli]") {
  const std::vector<std::vector<std::string>> invocations{
      {"cuts", kRadial, "--scenario", "load-shift-to-bus-4", "--at", "2"},
      {"cuts", kRadial, "--scenario", "load-shift-to-bus-4"},  // worst piece
      {"cuts", kRadial, "--pref", "1=1,2=1,5=1,6=1", "--pload", "3=0.25,4=2.75,5=0.5,6=0.5"}};
  for (const auto& args : invocations) {
    const CliResult r = runCli(args);
    REQUIRE(r.exit_code == 0);
    const json doc = parsedOutput(r);
    CHECK(schemaViolations(doc, "cuts.schema.json").empty());
    CHECK(doc["equilibrium_excluded"] == true);
    CHECK(doc["delta_omega_com"].get<double>() == Approx(0.0).margin(1e-12));
    CHECK(doc["exact"] == true);
    CHECK(doc["critical_cut"]["buses"] == json::array({"1", "2", "3"}));
    CHECK(doc["critical_cut"]["lines"] == json::array({"3-4"}));
    CHECK(doc["critical_cut"]["imbalance"].get<double>() == Approx(1.75).epsilon(1e-9));
    CHECK(doc["critical_cut"]["capacity"].get<double>() == Approx(1.5).epsilon(1e-12));
    CHECK(doc["loadability"].get<double>() == Approx(1.5 / 1.75).epsilon(1e-9));
  }
}

TEST_CASE("cedplan design: valid examples exit 0, the meshed one exits 1 with its reason", "[cli]") {
  for (const char* name : {"six_bus_radial", "grid_tied3", "star6"}) {
    const CliResult r = runCli({"design", sourcePath(std::string("examples/") + name + ".yaml")});
    INFO(name << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const json doc = parsedOutput(r);
    CHECK(schemaViolations(doc, "design.schema.json").empty());
    CHECK(doc["valid"] == true);
    for (const json& c : doc["checks"]) CHECK(c["pass"] == true);
  }
  const CliResult r = runCli({"design", sourcePath("examples/six_bus_meshed.yaml")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("no valid configuration") && Catch::Contains("Definition 6.6"));
  const json doc = parsedOutput(r);
  CHECK(doc["valid"] == false);
  CHECK(schemaViolations(doc, "design.schema.json").empty());
}

TEST_CASE("cedplan design -o writes the same document to a file", "[cli]") {
  const std::string path = tempPath("design.json");
  const CliResult to_file = runCli({"design", kRadial, "-o", path});
  REQUIRE(to_file.exit_code == 0);
  CHECK(to_file.out.empty());
  std::ifstream in(path);
  std::stringstream contents;
  contents << in.rdbuf();
  CHECK(contents.str() == runCli({"design", kRadial}).out);
  std::filesystem::remove(path);
}

TEST_CASE("usage errors exit 2 with a message naming the problem", "[cli]") {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases{
      {{"bounds", kRadial, "--key", "3-9"}, "no line with id '3-9'"},
      {{"bounds", kRadial, "--method", "exact"}, "'exact' is not one of"},
      {{"design", kRadial, "--gamma-margin", "0.5"}, "--gamma-margin = 0.5: must satisfy 1 <= gamma_margin < inf"},
      {{"design", kRadial, "--threads", "0"}, "--threads = 0: must satisfy 1 <= threads < inf"},
      {{"search", kRadial, "--time-limit", "-1"}, "--time-limit = -1: must satisfy 0 < time_limit < inf"},
      {{"run", kRadial, "--samples", "1000000"}, "--samples = 1000000: must satisfy 0 <= samples <= 100000"},
      {{"run", kRadial, "--series-samples", "1"}, "--series-samples = 1: must satisfy 2 <= series_samples <= 100000"},
      {{"run", kRadial, "-j", "0"}, "-j: must be at least 1"},
      {{"run", kRadial, "--detail", "some"}, "'some' is not one of"},
      {{"generate", "--buses", "100001", "-o", "/nonexistent-cedplan-dir"}, "--buses = 100001: more than --max-buses = 100000"},
      {{"--max-lines", "10", "generate", "--buses", "12", "-o", "/nonexistent-cedplan-dir"}, "11 lines: more than --max-lines = 10"},
      {{"design", kRadial, "--epsilon", "1.5"}, "0 < epsilon < 1"},
      {{"design", kRadial, "--placement", "left"}, "'left' is not one of"},
      {{"cuts", kRadial}, "give --scenario"},
      {{"cuts", kRadial, "--scenario", "nope"}, "no scenario named 'nope'"},
      {{"cuts", kRadial, "--pref", "9=1"}, "no bus with id '9'"},
      {{"cuts", kRadial, "--pref", "1=abc"}, "not a finite number"},
      {{"search", kRadial, "--mode", "best"}, "'best' is not one of all, irreducible, minimal"},
      {{"bounds", sourcePath("examples/does_not_exist.yaml")}, "does_not_exist.yaml"},
      {{"frobnicate"}, ""},
      {{}, ""},
  };
  for (const Case& c : cases) {
    const CliResult r = runCli(c.args);
    INFO("args: " << (c.args.empty() ? "" : c.args[0]) << " stderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(c.message));
  }
}

TEST_CASE("search refuses --mode all on a network where 2^L is hopeless unless forced", "[cli]") {
  // A 40-bus path: 39 lines, loads so light that every one of the 2^39 key sets is satisficing.
  const std::string path = tempPath("path40.yaml");
  {
    std::ofstream out(path);
    out << "cedplan: 1\nname: path\nbuses:\n";
    for (int b = 1; b <= 40; ++b)
      out << "  - {id: " << b << ", kind: inverter, R: 0.3, pg_min: 0, pg_max: 0.01, pl_max: 0.01}\n";
    out << "lines:\n";
    for (int b = 1; b < 40; ++b) out << "  - {from: " << b << ", to: " << b + 1 << ", B: 5, pmax: 4}\n";
  }
  const CliResult r = runCli({"search", path});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("--mode minimal") && Catch::Contains("--force"));
  const CliResult d = runCli({"design", path, "--search-mode", "all"});
  CHECK(d.exit_code == 2);
  CHECK_THAT(d.err, Catch::Contains("--key"));
  // The default minimal search scales: every set is satisficing, so the minimum is empty.
  const CliResult minimal = runCli({"design", path});
  CHECK(minimal.exit_code == 0);
  CHECK(parsedOutput(minimal)["key_lines"] == json::array());
  const CliResult forced = runCli({"search", path, "--method", "tightened", "--force", "--time-limit", "0.001"});
  CHECK(forced.exit_code == 0);
  CHECK(parsedOutput(forced)["complete"] == false);
  CHECK(parsedOutput(forced)["stopped_by"] == "time_limit");
  // Forced with no limit at all: bounded by the memory cap (64 MiB of tested sets), not by the
  // machine's memory (issue 15: this ran to 2.8 GB and SIGABRT).
  const CliResult unlimited = runCli({"search", path, "--method", "tightened", "--force"});
  CHECK(unlimited.exit_code == 0);
  const json capped = parsedOutput(unlimited);
  CHECK(capped["stopped_by"] == "memory_cap");
  CHECK(capped["complete"] == false);
  CHECK(capped["tested"].get<std::uint64_t>() < 100'000);
  CHECK_THAT(capped["note"].get<std::string>(), Catch::Contains("stopped by the memory cap (67108864 bytes of tested sets)"));
  std::filesystem::remove(path);
}

TEST_CASE("every file of the bad-input corpus exits 2 with file:line:column and the problem", "[cli][bad-input]") {
  std::ifstream manifest(sourcePath("tests/data/bad/manifest.tsv"));
  REQUIRE(manifest);
  const std::regex format(R"(^[^\n]*:[0-9]+:[0-9]+: error: .+ \(key '[^']*'\): .+)");
  std::string row;
  int files = 0;
  while (std::getline(manifest, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::istringstream fields(row);
    std::string file, line, substring;
    std::getline(fields, file, '\t');
    std::getline(fields, line, '\t');
    std::getline(fields, substring);
    const std::string path = sourcePath("tests/data/bad/" + file);
    const CliResult r = runCli({"validate", path});
    INFO(file << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(std::regex_search(r.err, format));
    CHECK_THAT(r.err, Catch::Contains(path + ":" + line + ":"));
    CHECK_THAT(r.err, Catch::Contains(substring));
    // The commands that do work report the same error the same way.
    const CliResult design = runCli({"design", path});
    CHECK(design.exit_code == 2);
    CHECK(design.out.empty());
    ++files;
  }
  CHECK(files >= 25);
}

TEST_CASE("validate accepts every example and reports each file", "[cli]") {
  std::vector<std::string> args{"validate"};
  for (const char* name : {"six_bus_radial", "six_bus_meshed", "star6", "grid_tied3"})
    args.push_back(sourcePath(std::string("examples/") + name + ".yaml"));
  const CliResult r = runCli(args);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("six_bus_radial.yaml: ok (6 buses, 5 lines, 1 scenarios)"));
  CHECK_THAT(r.out, Catch::Contains("grid_tied3.yaml: ok (4 buses, 3 lines, 1 scenarios)"));
}

TEST_CASE("why a search stopped is typed in the JSON: work_budget on a 300-bus radial network, none when complete",
          "[cli][budget]") {
  const cedplan::testing::ScratchDir dir("stopped-by");
  const CliResult generated = runCli({"generate", "--buses", "300", "--count", "1", "--seed", "3", "-o", dir.path().string()});
  REQUIRE(generated.exit_code == 0);
  const std::string net = (dir.path() / "generated-3.yaml").string();
  // Not --deployable: there the network's passive buses prove at once that no deployable set exists.
  // faithful: with kvl (the default) the nonlinear witnesses force every needed line of this tree
  // before the first test, and the search is proven within the budget.
  const CliResult cut = runCli({"search", net, "--mode", "minimal", "--method", "faithful", "--search-budget", "5"});
  REQUIRE(cut.exit_code == 0);
  const json search = parsedOutput(cut);
  CHECK(search["stopped_by"] == "work_budget");
  CHECK(search["complete"] == false);
  CHECK(search["proven"] == false);
  CHECK_THAT(search["note"].get<std::string>(), Catch::Contains("stopped by the work budget"));
  // design embeds the search, with the same typed stop, and says it in its reason (six-bus radial:
  // one unit of work does not reach {3-4}; faithful, since with kvl the witness of 3-4 forces it).
  const CliResult design =
      runCli({"design", sourcePath("examples/six_bus_radial.yaml"), "--method", "faithful", "--search-budget", "1"});
  CHECK(design.exit_code == 1);
  const json doc = parsedOutput(design);
  CHECK(doc["search"]["stopped_by"] == "work_budget");
  CHECK(doc["search"]["complete"] == false);
  CHECK_THAT(doc["reason"].get<std::string>(), Catch::EndsWith("(the search stopped at its work budget)"));
  const CliResult complete = runCli({"search", sourcePath("examples/six_bus_radial.yaml"), "--mode", "minimal", "--deployable"});
  REQUIRE(complete.exit_code == 0);
  CHECK(parsedOutput(complete)["stopped_by"] == "none");
  CHECK(parsedOutput(complete)["proven"] == true);
}

TEST_CASE("cedplan search --search-budget stops after exactly N tests, and N = 2^L is the full search", "[cli][budget]") {
  const std::string net = sourcePath("examples/six_bus_radial.yaml");
  // Five lines: 2^5 = 32 subsets; the 16 satisficing ones are the supersets of {3-4} (Table 5.2).
  const CliResult cut = runCli({"search", net, "--mode", "all", "--search-budget", "5"});
  REQUIRE(cut.exit_code == 0);
  const json partial = parsedOutput(cut);
  CHECK(partial["complete"] == false);
  CHECK(partial["stopped_by"] == "work_budget");
  CHECK(partial["tested"] == 5);
  CHECK(partial["satisficing_count"].get<int>() <= 5);
  for (const json& set : partial["satisficing"]) {
    bool has_key = false;
    for (const json& id : set) has_key = has_key || id == "3-4";
    CHECK(has_key);
  }
  const CliResult full = runCli({"search", net, "--mode", "all", "--search-budget", "32"});
  REQUIRE(full.exit_code == 0);
  const json whole = parsedOutput(full);
  CHECK(whole["complete"] == true);
  CHECK(whole["stopped_by"] == "none");
  CHECK(whole["tested"] == 32);
  CHECK(whole["satisficing_count"] == 16);

  const CliResult zero = runCli({"search", net, "--search-budget", "0"});
  CHECK(zero.exit_code == 2);
  CHECK(zero.err.find("--search-budget") != std::string::npos);
}

TEST_CASE("cuts on a lossy network: exact is false and the lossy note says why (issue 11 item 9)", "[cli]") {
  std::ifstream in(sourcePath("examples/six_bus_radial.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string line = "{from: 3, to: 4, B: 1.5, ";
  const std::size_t at = yaml.find(line);
  REQUIRE(at != std::string::npos);
  yaml.insert(at + line.size(), "G: 0.2, ");
  const cedplan::testing::ScratchDir dir("lossy-cuts");
  const CliResult r = runCli({"cuts", dir.write("lossy.yaml", yaml), "--scenario", "load-shift-to-bus-4"});
  REQUIRE(r.exit_code == 0);
  const json doc = parsedOutput(r);
  CHECK(schemaViolations(doc, "cuts.schema.json").empty());
  CHECK(doc["exact"] == false);
  CHECK_THAT(doc["lossy_note"].get<std::string>(), Catch::Contains("proven for lossless networks"));
  const CliResult lossless = runCli({"cuts", sourcePath("examples/six_bus_radial.yaml"), "--scenario", "load-shift-to-bus-4"});
  CHECK(parsedOutput(lossless)["exact"] == true);
  CHECK_FALSE(parsedOutput(lossless).contains("lossy_note"));
}

TEST_CASE("bounds on a meshed network without a key line says unbounded_cycle with what to do (issue 11)",
          "[cli][bounds][issue11]") {
  const CliResult r = runCli({"bounds", sourcePath("examples/six_bus_meshed.yaml"), "--method", "faithful"});
  REQUIRE(r.exit_code == 0);
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  CHECK(doc["status"] == "unbounded_cycle");
  CHECK(schemaViolations(doc, "bounds.schema.json").empty());
  CHECK_THAT(doc["hint"].get<std::string>(), Catch::Contains("--method kvl") && Catch::Contains("lp") && Catch::Contains("--key"));
  CHECK_THAT(r.err, Catch::StartsWith("cedplan bounds: unbounded_cycle: Procedure 5.1"));
  // With the hint's advice it answers: lp and kvl both bound a key-free cycle.
  for (const char* method : {"kvl", "lp"}) {
    const CliResult other = runCli({"bounds", sourcePath("examples/six_bus_meshed.yaml"), "--method", method});
    REQUIRE(other.exit_code == 0);
    CHECK(nlohmann::json::parse(other.out)["status"] == "ok");
    CHECK(other.err.empty());
  }
}

namespace {

// `cedplan run NET ARGS... -o FILE`: the report's bytes (exit 0 or 1: a verdict, not an error).
std::string runReportBytes(const std::string& network, std::vector<std::string> args, const std::string& name) {
  const cedplan::testing::ScratchDir dir("run-" + name);
  args.insert(args.begin(), {"run", network});
  args.insert(args.end(), {"-o", dir / "report.json"});
  const CliResult r = runCli(args);
  INFO(name << ": " << r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  return cedplan::testing::readFileBytes(dir / "report.json");
}

// max |P|/pmax over a full run's lines, and its line id.
std::pair<double, std::string> worstLine(const json& run) {
  std::pair<double, std::string> worst{-1.0, ""};
  for (const json& l : run["lines"]) {
    const double loading = l["max_abs_flow"].get<double>() / l["pmax"].get<double>();
    if (loading > worst.first) worst = {loading, l["id"].get<std::string>()};
  }
  return worst;
}

}  // namespace

TEST_CASE("run -j 1, 2 and 3 write byte-identical reports on the examples (issue 13 item 2)", "[cli][run][jobs]") {
  for (const char* example : {"six_bus_radial", "six_bus_meshed", "grid_tied3"}) {
    const std::string network = sourcePath(std::string("examples/") + example + ".yaml");
    const std::string one = runReportBytes(network, {"--samples", "4", "-j", "1"}, example);
    REQUIRE(json::parse(one)["scenarios"].size() > 4);
    for (const char* jobs : {"2", "3"}) {
      INFO(example << " -j " << jobs);
      CHECK(runReportBytes(network, {"--samples", "4", "-j", jobs}, example) == one);
    }
  }
  // The same in full detail, and with the default (one worker per core).
  const std::string full = runReportBytes(kRadial, {"--samples", "4", "-j", "1", "--detail", "full"}, "full");
  CHECK(runReportBytes(kRadial, {"--samples", "4", "-j", "3", "--detail", "full"}, "full") == full);
  CHECK(runReportBytes(kRadial, {"--samples", "4", "--detail", "full"}, "full") == full);
}

TEST_CASE("run --detail summary keeps every scenario's summary and the deciding scenarios in full (issue 13 item 4)",
          "[cli][run][detail]") {
  for (const char* example : {"six_bus_radial", "six_bus_meshed"}) {  // a valid design; plain droop audited alone
    INFO(example);
    const std::string network = sourcePath(std::string("examples/") + example + ".yaml");
    const json summary = json::parse(runReportBytes(network, {"--samples", "6"}, example));
    const json full = json::parse(runReportBytes(network, {"--samples", "6", "--detail", "full"}, example));
    CHECK(schemaViolations(summary, "run.schema.json").empty());
    CHECK(schemaViolations(full, "run.schema.json").empty());
    CHECK(summary["detail"] == "summary");
    CHECK_FALSE(full.contains("detail"));
    // Everything but the scenarios is the same.
    for (const auto& [key, value] : full.items())
      if (key != "scenarios") CHECK(summary[key] == value);
    REQUIRE(summary["scenarios"].size() == full["scenarios"].size());
    std::size_t in_full = 0;
    for (std::size_t i = 0; i < full["scenarios"].size(); ++i) {
      const json& s = summary["scenarios"][i];
      const json& f = full["scenarios"][i];
      CHECK(s["name"] == f["name"]);
      CHECK(s["theorem_3_1"] == f["theorem_3_1"]);
      CHECK_FALSE(f.contains("detail"));
      const bool ced_ran = !f["ced"].is_null();
      if (s["detail"] == "full") {
        ++in_full;
        CHECK_FALSE(s["full_because"].empty());
        CHECK(s["ced"] == f["ced"]);
        CHECK(s["droop"] == f["droop"]);
      } else {
        CHECK_FALSE(s.contains("full_because"));
        for (const char* control : {"ced", "droop"}) {
          if (f[control].is_null()) {
            CHECK(s[control].is_null());
            continue;
          }
          const json& run = s[control];
          CHECK_FALSE(run.contains("lines"));
          CHECK_FALSE(run.contains("buses"));
          CHECK(run["status"] == f[control]["status"]);
          CHECK(run["synchronized"] == f[control]["synchronized"]);
          CHECK(run["ced"] == f[control]["ced"]);
          CHECK(run["worst_line"]["id"] == worstLine(f[control]).second);
          CHECK(run["worst_line"]["max_abs_flow_over_pmax"].get<double>() ==
                Approx(worstLine(f[control]).first).epsilon(1e-12));
          json violated = json::array();
          for (const json& l : f[control]["lines"])
            if (l["violated"] == true) violated.push_back(l["id"]);
          CHECK(run["violated_lines"] == violated);
        }
      }
      // The scenario's verdict is what its full CED run says.
      bool held = ced_ran && f["ced"]["status"] == "ok" && f["ced"]["synchronized"] == true;
      if (ced_ran)
        for (const json& l : f["ced"]["lines"]) held = held && l["violated"] == false;
      CHECK(s["verdict"] == (!ced_ran ? "not_run" : held ? "held" : "failed"));
    }
    CHECK(in_full >= 2);
    CHECK(in_full < full["scenarios"].size() / 2);
    // The scenarios the verdict names are among those in full, with the reason.
    const auto reasonsOf = [&](const json& name) {
      for (const json& s : summary["scenarios"])
        if (s["name"] == name) return s.value("full_because", json::array());
      return json::array();
    };
    const auto has = [](const json& reasons, const char* r) {
      return std::find(reasons.begin(), reasons.end(), json(r)) != reasons.end();
    };
    if (!summary["verdict"]["worst_line_loading"].is_null())
      CHECK(has(reasonsOf(summary["verdict"]["worst_line_loading"]["scenario"]), "worst_ced_loading"));
    CHECK(has(reasonsOf(summary["verdict"]["worst_droop_line_loading"]["scenario"]), "worst_droop_loading"));
    for (const json& s : summary["scenarios"])
      if (s["origin"] == "file") CHECK(has(s["full_because"], "file"));
  }
}

TEST_CASE("run: the summary report of a larger network is a fraction of the full one (issue 13 item 4)",
          "[cli][run][detail]") {
  const cedplan::testing::ScratchDir dir("run-size");
  REQUIRE(runCli({"generate", "--buses", "80", "--extra-lines", "4", "--seed", "3", "--prefix", "big", "-o",
                  dir.path().string()})
              .exit_code == 0);
  const std::string network = dir / "big-3.yaml";
  const std::vector<std::string> args{"--samples", "16", "--no-stress", "--search-budget", "200"};
  const std::string summary = runReportBytes(network, args, "size");
  std::vector<std::string> full_args = args;
  full_args.insert(full_args.end(), {"--detail", "full"});
  const std::string full = runReportBytes(network, full_args, "size");
  const json s = json::parse(summary);
  const json f = json::parse(full);
  CHECK(schemaViolations(s, "run.schema.json").empty());
  REQUIRE(s["scenarios"].size() == f["scenarios"].size());
  REQUIRE(s["scenarios"].size() >= 16);
  // A summarized scenario's size does not grow with the network's lines and buses: ~1-2 KB here,
  // where a scenario in full is tens of KB.
  // With a valid design a scenario holds two runs (CED and plain droop): the bound is per run.
  std::size_t summarized = 0, summarized_runs = 0, summarized_bytes = 0, full_bytes = 0, full_count = 0;
  for (std::size_t i = 0; i < s["scenarios"].size(); ++i) {
    if (s["scenarios"][i]["detail"] == "summary") {
      ++summarized;
      for (const char* control : {"ced", "droop"})
        if (s["scenarios"][i].contains(control) && !s["scenarios"][i][control].is_null()) ++summarized_runs;
      summarized_bytes += s["scenarios"][i].dump(2).size();
    }
    ++full_count;
    full_bytes += f["scenarios"][i].dump(2).size();
  }
  REQUIRE(summarized > 0);
  INFO("summary " << summary.size() << " B, full " << full.size() << " B, " << summarized << " summarized");
  REQUIRE(summarized_runs >= summarized);
  CHECK(summarized_bytes / summarized_runs < 4000);
  CHECK(full_bytes / full_count > 10 * (summarized_bytes / summarized));
  CHECK(summary.size() * 2 < full.size());
}

TEST_CASE("search shows the nonlinear witness of each key line: on six-bus radial, a range point where 3-4 carries "
          "more than pmax with the other lines within theirs (tree flows by hand)",
          "[cli][witness]") {
  const CliResult r = runCli({"search", sourcePath("examples/six_bus_radial.yaml"), "--mode", "minimal"});
  REQUIRE(r.exit_code == 0);
  const json doc = parsedOutput(r);
  CHECK(doc["method"] == "kvl");
  CHECK(doc["forced"] == json::array({"3-4"}));
  REQUIRE(doc["witnesses"].size() == 1);
  const json& w = doc["witnesses"][0];
  CHECK(w["line"] == "3-4");
  CHECK(w["needed"] == true);
  // On a tree the flows follow from the injections alone (Kirchhoff's current law): 3-4 carries
  // what buses 1, 2, 3 inject; 1-3 and 2-3 what buses 1 and 2 inject; 4-5 and 4-6 minus what 5 and
  // 6 inject. Buses in file order 1..6, lines 1-3, 2-3, 3-4, 4-5, 4-6 with pmax 1.5, 1.5, 1, 1.5, 1.5.
  std::vector<double> s(6);
  double balance = 0.0;
  const std::vector<double> pg_min{0, 0, -1, -1, 0, 0}, pg_max{1, 1, 1, 1, 1, 1}, pl_max{1, 1, 4, 4, 1, 1};
  for (std::size_t k = 0; k < 6; ++k) {
    const double pref = w["point"]["pref"][k].get<double>(), pload = w["point"]["pload"][k].get<double>();
    CHECK(pref >= pg_min[k] - 1e-12);
    CHECK(pref <= pg_max[k] + 1e-12);
    CHECK(pload >= -1e-12);
    CHECK(pload <= pl_max[k] + 1e-12);
    s[k] = pref - pload;
    balance += s[k];
  }
  CHECK(std::abs(balance) < 1e-9);
  const double f34 = s[0] + s[1] + s[2];
  CHECK(w["flow"].get<double>() == Approx(f34).margin(1e-6));
  CHECK(std::abs(f34) > 1.0);
  CHECK(std::abs(f34) <= 1.5);  // the capacity B*V*V: a cohesive state
  for (const double f : {s[0], s[1], -s[4], -s[5]}) CHECK(std::abs(f) <= 1.5);
  CHECK(w["others_max_loading"].get<double>() <= 1.0);
  CHECK(schemaViolations(doc, "search.schema.json").empty());
}
