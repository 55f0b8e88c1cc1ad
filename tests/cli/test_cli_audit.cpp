// `cedplan audit NET` as a user runs it: JSON valid against schemas/audit.schema.json, the CSV
// equal to the JSON's lines, the HTML page, N-1, and the exit codes of bad input (SPEC §11).
#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::readFileBytes;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::scratchPath;
using cedplan::testing::sourcePath;
using nlohmann::json;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string text(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  return v.dump();
}

}  // namespace

TEST_CASE("audit: JSON follows its schema, CSV equals the JSON, HTML page", "[cli][audit]") {
  const std::string out = scratchPath("audit", "meshed.json"), csv = scratchPath("audit", "meshed.csv"),
                    html = scratchPath("audit", "meshed.html");
  const CliResult r = runCli({"audit", sourcePath("examples/six_bus_meshed.yaml"), "--contingencies", "n-1", "-j", "2",
                              "-o", out, "--csv", csv, "--html", html});
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("cedplan audit: ") != std::string::npos);
  CHECK(r.err.find("whole-range loadability") != std::string::npos);
  const json doc = json::parse(readFileBytes(out));
  const auto violations = schemaViolations(doc, "audit.schema.json");
  for (const auto& v : violations) UNSCOPED_INFO(v);
  CHECK(violations.empty());
  CHECK(doc["command"] == "audit");
  CHECK(doc["method"] == "kvl");
  CHECK(doc["contingencies"]["mode"] == "n-1");
  CHECK(doc["contingencies"]["count"] == doc["lines"].size());

  std::istringstream rows(readFileBytes(csv));
  std::string header;
  std::getline(rows, header);
  const std::vector<std::string> names = split(header);
  REQUIRE(names.size() == 17);
  std::size_t i = 0;
  for (std::string row; std::getline(rows, row); ++i) {
    REQUIRE(i < doc["lines"].size());
    const json& l = doc["lines"][i];
    const std::vector<std::string> cells = split(row);
    REQUIRE(cells.size() == names.size());
    CHECK(cells[0] == text(l["rank"]));
    CHECK(cells[1] == text(l["id"]));
    CHECK(cells[7] == text(l["bound"]));
    CHECK(cells[8] == text(l["loading"]));
    CHECK(cells[9] == (l["witness"].is_null() ? "" : text(l["witness"]["abs_flow"])));
    CHECK(cells[12] == text(l["dc"]["max"]));
    CHECK(cells[14] == text(l["needs_ced"]));
    CHECK(cells[15] == (l["n1"].is_null() ? "" : text(l["n1"]["worst_loading"])));
  }
  CHECK(i == doc["lines"].size());

  const std::string page = readFileBytes(html);
  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(page.find("data-loading=") != std::string::npos);
  CHECK(page.find("id=\"contingencies\"") != std::string::npos);
  CHECK(page.find("http://") == std::string::npos);
  for (const std::string& f : {out, csv, html}) std::filesystem::remove(f);
}

TEST_CASE("audit of a radial network: exact λ*, every N-1 case islands", "[cli][audit]") {
  const CliResult r = runCli({"audit", sourcePath("examples/six_bus_radial.yaml"), "--contingencies", "n-1", "--method", "lp"});
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const json doc = json::parse(r.out);
  CHECK(schemaViolations(doc, "audit.schema.json").empty());
  CHECK(doc["loadability"]["exact"] == true);
  CHECK(doc["loadability"]["method"] == "tree");
  CHECK(doc["synchronization"]["dcb"]["approximate"] == false);
  CHECK(doc["contingencies"]["islanding_count"] == 5);
  for (const json& c : doc["contingencies"]["cases"]) CHECK(c["islands"].size() == 2);
}

TEST_CASE("audit: bad input and bad options exit 2 with a message", "[cli][audit]") {
  const CliResult faithful = runCli({"audit", sourcePath("examples/six_bus_meshed.yaml"), "--method", "faithful"});
  CHECK(faithful.exit_code == 2);
  CHECK(faithful.err.find("lp or kvl") != std::string::npos);
  const CliResult unknown = runCli({"audit", sourcePath("examples/six_bus_meshed.yaml"), "--contingencies", "n-2"});
  CHECK(unknown.exit_code == 2);
  const CliResult missing = runCli({"audit", "/nonexistent/net.yaml"});
  CHECK(missing.exit_code == 2);
  const CliResult jobs = runCli({"audit", sourcePath("examples/six_bus_meshed.yaml"), "-j", "0"});
  CHECK(jobs.exit_code == 2);
}
