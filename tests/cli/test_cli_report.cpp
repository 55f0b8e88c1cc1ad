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

namespace {

// The number of `needle`s in `text` between `from` and the next `to` after it.
std::size_t countBetween(const std::string& text, const std::string& from, const std::string& to,
                         const std::string& needle) {
  const std::size_t begin = text.find(from);
  if (begin == std::string::npos) return 0;
  const std::size_t end = text.find(to, begin);
  std::size_t count = 0;
  for (std::size_t at = text.find(needle, begin); at != std::string::npos && at < end; at = text.find(needle, at + 1))
    ++count;
  return count;
}

}  // namespace

TEST_CASE("report reads summary and full run reports; a summary's lines beyond pmax are still checked (issue 13)",
          "[cli][report][detail]") {
  const cedplan::testing::ScratchDir dir("report-detail");
  const std::string summary = dir / "summary.json", full = dir / "full.json";
  REQUIRE(runCli({"run", kGrid, "--samples", "3", "--series", "-o", summary}).exit_code == 0);
  REQUIRE(runCli({"run", kGrid, "--samples", "3", "--series", "--detail", "full", "-o", full}).exit_code == 0);
  json doc = json::parse(readFileBytes(summary));
  REQUIRE(doc["detail"] == "summary");
  std::string pages[2];
  for (int k = 0; k < 2; ++k) {
    const CliResult r = runCli({"report", k == 0 ? summary : full, "-o", dir / "page.html"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    pages[k] = readFileBytes(dir / "page.html");
  }
  // The same verdict box, the same scenario table (every scenario, summary or not), and plots of
  // scenarios in full only.
  const auto section = [](const std::string& page, const std::string& id) {
    const std::size_t at = page.find("<section id=\"" + id + "\"");
    return at == std::string::npos ? std::string() : page.substr(at, page.find("</section>", at) - at);
  };
  CHECK(section(pages[0], "verdict") == section(pages[1], "verdict"));
  CHECK_FALSE(section(pages[0], "scenarios").empty());
  CHECK(section(pages[0], "line-loading") == section(pages[1], "line-loading"));
  for (const json& s : doc["scenarios"]) {
    CHECK(pages[0].find(s["name"].get<std::string>()) != std::string::npos);
    if (s["detail"] == "summary") CHECK_FALSE(s["ced"].contains("series"));
  }
  CHECK(pages[0].find("<polyline") != std::string::npos);
  // A summarized scenario edited to exceed a pmax under CED no longer matches the verdict's counts.
  bool edited = false;
  for (json& s : doc["scenarios"])
    if (!edited && s["detail"] == "summary" && s["ced"].is_object()) {
      s["ced"]["violated_lines"] = json::array({"2-4"});
      edited = true;
    }
  REQUIRE(edited);
  cedplan::testing::writeFileBytes(dir / "edited.json", doc.dump(2));
  const CliResult refused = runCli({"report", dir / "edited.json"});
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.err, Catch::Contains("an inconsistent `cedplan run` report") && Catch::Contains("CED failures"));
}

TEST_CASE("html of a larger network: long tables show their 30 weightiest rows, the rest collapsed (issue 13 item 4)",
          "[cli][report][detail]") {
  const cedplan::testing::ScratchDir dir("report-large");
  REQUIRE(runCli({"generate", "--buses", "60", "--extra-lines", "3", "--seed", "5", "--prefix", "big", "-o",
                  dir.path().string()})
              .exit_code == 0);
  const CliResult r = runCli({"run", dir / "big-5.yaml", "--samples", "34", "--no-stress", "--search-budget", "200",
                              "--html", dir / "big.html", "-o", dir / "big.json"});
  INFO(r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  const std::string page = readFileBytes(dir / "big.html");
  const json doc = json::parse(readFileBytes(dir / "big.json"));
  REQUIRE(doc["scenarios"].size() > 30);
  REQUIRE(doc["line_loading"].size() > 30);
  for (const char* id : {"line-loading", "scenarios"}) {
    INFO(id);
    const std::string start = std::string("<section id=\"") + id + "\"";
    // The header row and 30 rows before the <details>, every row in all.
    CHECK(countBetween(page, start, "<details class=\"more-rows\">", "<tr>") == 31);
    const std::size_t rows = std::string(id) == "scenarios" ? doc["scenarios"].size() : doc["line_loading"].size();
    CHECK(countBetween(page, start, "</section>", "<tr>") == rows + 2);  // a header row in each table
  }
  // The most loaded line under plain droop is among the rows shown.
  const std::string worst = doc["verdict"]["worst_droop_line_loading"]["line"].get<std::string>();
  const std::size_t shown_end = page.find("<details class=\"more-rows\">", page.find("<section id=\"line-loading\""));
  CHECK(page.find("<td>" + worst + "</td>", page.find("<section id=\"line-loading\"")) < shown_end);
}
