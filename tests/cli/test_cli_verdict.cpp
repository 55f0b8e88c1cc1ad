// Issue 11 item 5: one verdict, rendered alike by the JSON report, the HTML report and the summary
// on stderr, on every example and on generated networks; remedies in all three.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/json_schema.hpp"
#include "../support/run_cli.hpp"
#include "../support/scratch_files.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/verdict_summary.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::sourcePath;
using json = nlohmann::ordered_json;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// The value of data-NAME="..." on the HTML verdict section.
std::string dataAttribute(const std::string& html, const std::string& name) {
  const std::size_t section = html.find("<section id=\"verdict\"");
  REQUIRE(section != std::string::npos);
  const std::size_t end = html.find('>', section);
  const std::string tag = html.substr(section, end - section);
  const std::string key = "data-" + name + "=\"";
  const std::size_t at = tag.find(key);
  REQUIRE(at != std::string::npos);
  const std::size_t from = at + key.size();
  return tag.substr(from, tag.find('"', from) - from);
}

// The three renderings of one run agree on every figure of the verdict.
void checkAgreement(const std::string& network, const std::vector<std::string>& extra = {}) {
  const cedplan::testing::ScratchDir dir("verdict");
  const std::string report = (dir.path() / "r.json").string(), html = (dir.path() / "r.html").string();
  std::vector<std::string> args{"run", network, "-o", report, "--html", html, "--samples", "5"};
  args.insert(args.end(), extra.begin(), extra.end());
  const CliResult r = runCli(args);
  INFO(network << "\n" << r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  const json doc = json::parse(readAll(report));
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  const cedplan::VerdictSummary verdict = cedplan::verdictFromJson(doc["verdict"]);
  // JSON -> typed value -> JSON is the identity on the verdict object.
  CHECK(cedplan::verdictJson(verdict) == doc["verdict"]);
  const std::string page = readAll(html);
  CHECK(dataAttribute(page, "verdict") == doc["verdict"]["status"].get<std::string>());
  CHECK(dataAttribute(page, "control") == doc["verdict"]["control"].get<std::string>());
  CHECK(dataAttribute(page, "scenarios") == std::to_string(verdict.scenarios));
  CHECK(dataAttribute(page, "held") == std::to_string(verdict.ced_held));
  CHECK(dataAttribute(page, "droop-overloads") == std::to_string(verdict.droop_overloads));
  CHECK(dataAttribute(page, "droop-losses") == std::to_string(verdict.droop_losses));
  CHECK(dataAttribute(page, "rating-status") == doc["verdict"]["rating_status"].get<std::string>());
  CHECK(std::stod(dataAttribute(page, "rating-excess")) == Approx(verdict.rating_excess).margin(1e-9));
  // The summary says the same sentences, and the verdict.
  CHECK_THAT(r.err, Catch::Contains(cedplan::heldSentence(verdict)));
  CHECK_THAT(r.err, Catch::Contains(cedplan::droopSentence(verdict)));
  CHECK_THAT(r.err, Catch::Contains(cedplan::ratingSentence(verdict)));
  CHECK_THAT(r.err, Catch::Contains("verdict: " + doc["verdict"]["status"].get<std::string>()));
  // The counts are those of the scenarios themselves (a run in full: its lines; a run's summary,
  // run --detail summary: its violated_lines).
  const auto violates = [](const json& run) {
    if (!run.contains("lines")) return !run["violated_lines"].empty();
    bool over = false;
    for (const json& l : run["lines"]) over = over || l["violated"] == true;
    return over;
  };
  std::size_t held = 0, overloads = 0;
  for (const json& s : doc["scenarios"]) {
    if (s["ced"].is_null()) continue;
    held += s["ced"]["status"] == "ok" && s["ced"]["synchronized"] == true && !violates(s["ced"]) ? 1 : 0;
  }
  for (const json& s : doc["scenarios"])
    overloads += (violates(s["droop"]) && s["droop"]["synchronized"] == true) ? 1 : 0;
  CHECK(held == verdict.ced_held);
  CHECK(overloads == verdict.droop_overloads);
  // Remedies: every one in the summary and in the HTML, with its why.
  for (const std::string& line : cedplan::remedyLines(doc["remedies"])) {
    CHECK_THAT(r.err, Catch::Contains(line));
  }
  for (const json& remedy : doc["remedies"]) {
    CHECK_THAT(page, Catch::Contains(remedy["kind"].get<std::string>()));
  }
  if (doc["verdict"]["status"] == "valid") CHECK(doc["remedies"].empty());
}

}  // namespace

TEST_CASE("verdict: JSON, HTML and summary agree on every example", "[cli][verdict]") {
  for (const char* example : {"examples/six_bus_radial.yaml", "examples/grid_tied3.yaml", "examples/star6.yaml",
                              "examples/six_bus_meshed.yaml"}) {
    checkAgreement(sourcePath(example));
  }
}

TEST_CASE("verdict: JSON, HTML and summary agree on generated trees and meshes", "[cli][verdict]") {
  const cedplan::testing::ScratchDir dir("verdict-generated");
  REQUIRE(runCli({"generate", "--buses", "7", "--count", "3", "--seed", "11", "-o", dir.path().string()}).exit_code == 0);
  REQUIRE(runCli({"generate", "--buses", "6", "--extra-lines", "1", "--count", "2", "--seed", "21", "--prefix", "mesh",
                  "-o", dir.path().string()})
              .exit_code == 0);
  for (const char* name : {"generated-11", "generated-12", "generated-13", "mesh-21", "mesh-22"})
    checkAgreement((dir.path() / (std::string(name) + ".yaml")).string());
}

TEST_CASE("verdict: with no valid design, run audits plain droop only and says so", "[cli][verdict]") {
  const cedplan::testing::ScratchDir dir("verdict-audit");
  const std::string report = (dir.path() / "r.json").string();
  const CliResult r = runCli({"run", sourcePath("examples/six_bus_meshed.yaml"), "-o", report, "--samples", "3"});
  INFO(r.err);
  CHECK(r.exit_code == 1);
  const json doc = json::parse(readAll(report));
  CHECK(doc["verdict"]["status"] == "invalid");
  CHECK(doc["verdict"]["control"] == "droop_only");
  CHECK(doc["verdict"]["scenarios_held"] == 0);
  CHECK(doc["verdict"]["ced_failures"] == 0);
  CHECK(doc["configuration"].empty());
  REQUIRE_FALSE(doc["scenarios"].empty());
  for (const json& s : doc["scenarios"]) {
    CHECK(s["ced"].is_null());
    CHECK(s["droop"]["status"].is_string());
  }
  for (const json& row : doc["line_loading"]) CHECK(row["ced_max_loading"].is_null());
  CHECK_THAT(r.err, Catch::Contains("plain droop alone was audited"));
  // The reasons are the design's only: no CED run was judged.
  for (const json& reason : doc["verdict"]["reasons"]) CHECK_THAT(reason.get<std::string>(), !Catch::Contains("under CED"));
  CHECK(doc["verdict"]["reasons"].size() == 1);
  CHECK_THAT(r.err, !Catch::Contains("the CED configuration"));
}
