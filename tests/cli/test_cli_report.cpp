// `cedplan run --html` and `cedplan report` as a user runs them.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::sourcePath;
using nlohmann::json;

using cedplan::testing::readFileBytes;
using cedplan::testing::scratchPath;

namespace {

const std::string kGrid = sourcePath("examples/grid_tied3.yaml");

}  // namespace

TEST_CASE("run --html writes the HTML report; the JSON keeps its shape without series", "[cli][report]") {
  const std::string html = scratchPath("report", "grid.html"), report = scratchPath("report", "grid.json");
  const CliResult r = runCli({"run", kGrid, "--samples", "3", "--html", html, "-o", report});
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);  // needs_larger_ced_rating is exit 0
  const std::string page = readFileBytes(html);
  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(page.find("data-verdict=\"needs_larger_ced_rating\"") != std::string::npos);
  CHECK(page.find("class=\"network-diagram\"") != std::string::npos);
  CHECK(page.find("<polyline") != std::string::npos);  // --html collects the series for the plots
  CHECK(page.find("http://") == std::string::npos);
  CHECK(page.find("https://") == std::string::npos);
  const json doc = json::parse(readFileBytes(report));
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  for (const json& s : doc["scenarios"]) {
    CHECK_FALSE(s["ced"].contains("series"));  // not asked for with --series
    CHECK_FALSE(s["droop"].contains("series"));
  }
  std::filesystem::remove(html);
  std::filesystem::remove(report);
}

TEST_CASE("report REPORT.json gives the same bytes as run --html for the same run", "[cli][report]") {
  const std::string direct = scratchPath("report", "direct.html"), report = scratchPath("report", "series.json"), later = scratchPath("report", "later.html");
  REQUIRE(runCli({"run", kGrid, "--samples", "3", "--series", "--html", direct, "-o", report}).exit_code == 0);
  const json doc = json::parse(readFileBytes(report));
  CHECK(doc["scenarios"][0]["ced"].contains("series"));  // --series given: the JSON has them too
  const CliResult r = runCli({"report", report, "-o", later});
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  CHECK(readFileBytes(later) == readFileBytes(direct));
  // To stdout without -o.
  const CliResult out = runCli({"report", report});
  CHECK(out.exit_code == 0);
  CHECK(out.out == readFileBytes(direct));
  for (const std::string& p : {direct, report, later}) std::filesystem::remove(p);
}

TEST_CASE("report of a run without --series: tables, no plots, and a note to rerun", "[cli][report]") {
  const std::string report = scratchPath("report", "plain.json"), html = scratchPath("report", "plain.html");
  REQUIRE(runCli({"run", kGrid, "--samples", "0", "--no-stress", "-o", report}).exit_code == 0);
  const CliResult r = runCli({"report", report, "-o", html});
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("has no time series") != std::string::npos);
  const std::string page = readFileBytes(html);
  CHECK(page.find("rerun with") != std::string::npos);
  CHECK(page.find("<polyline") == std::string::npos);
  CHECK(page.find("class=\"network-diagram\"") != std::string::npos);
  std::filesystem::remove(report);
  std::filesystem::remove(html);
}

TEST_CASE("report refuses what is not a run report with exit 2 and says why", "[cli][report]") {
  const std::string bounds = scratchPath("report", "bounds.json"), html = scratchPath("report", "never.html");
  REQUIRE(runCli({"bounds", kGrid, "-o", bounds}).exit_code == 0);
  const CliResult other = runCli({"report", bounds, "-o", html});
  CHECK(other.exit_code == 2);
  CHECK(other.err.find("not a `cedplan run` report") != std::string::npos);
  CHECK(other.err.find("`cedplan bounds`") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(html));
  const CliResult yaml = runCli({"report", kGrid});
  CHECK(yaml.exit_code == 2);
  CHECK(yaml.err.find("not a JSON document") != std::string::npos);
  const CliResult missing = runCli({"report", scratchPath("report", "does-not-exist.json")});
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("cannot read") != std::string::npos);
  std::filesystem::remove(bounds);
}
