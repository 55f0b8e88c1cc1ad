// `simulate --config` and `run --config` with a hand-written configuration file
// (docs/file-format.md, Configuration files).
#include <catch2/catch.hpp>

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
const std::string kRadial = sourcePath("examples/six_bus_radial.yaml");
const char* kAllIncident = R"({"control": [{"bus": "3", "law": "all_incident", "epsilon": 0.1, "C": 0.1},
                                          {"bus": "4", "law": "all_incident", "epsilon": 0.1, "C": 0.1}]})";
}  // namespace

TEST_CASE("simulate --config: all-incident CED at 3 and 4 holds load-shift-to-bus-4 that droop loses", "[cli][config]") {
  const ScratchDir dir("cli-config");
  const std::string cfg = dir.write("cfg.json", kAllIncident);
  const CliResult r = runCli({"simulate", kRadial, "--config", cfg, "--scenario", "load-shift-to-bus-4"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json doc = json::parse(r.out);
  CHECK(schemaViolations(doc, "simulate.schema.json").empty());
  CHECK(doc["synchronized"] == true);
  REQUIRE(doc["ced"].size() == 2);
  CHECK(doc["ced"][0]["law"] == "all_incident");
  CHECK(doc["ced"][0]["line"] == "3-4");  // its most pressed line
  CHECK_FALSE(doc["ced"][0].contains("gamma_max"));
  for (const json& l : doc["lines"]) CHECK(l["violated"] == false);
}

TEST_CASE("run --config: verified without a design; --key with it is a usage error; a bad file is located", "[cli][config]") {
  const ScratchDir dir("cli-config");
  const std::string cfg = dir.write("cfg.json", kAllIncident);
  const std::string out = dir / "run.json";
  const CliResult r = runCli({"run", kRadial, "--config", cfg, "--samples", "4", "-j", "1", "-o", out});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json doc = json::parse(cedplan::testing::readFileBytes(out));
  const std::vector<std::string> violations = schemaViolations(doc, "run.schema.json");
  for (const std::string& v : violations) UNSCOPED_INFO(v);
  CHECK(violations.empty());
  CHECK(doc["configuration_source"] == "given");
  CHECK(doc["design"]["control"].size() == 2);
  CHECK(r.err.find("configuration: given (--config)") != std::string::npos);

  CHECK(runCli({"run", kRadial, "--config", cfg, "--key", "3-4"}).exit_code == 2);
  const std::string bad = dir.write("bad.json", "{\"control\": [\n  {\"bus\": \"3\", \"law\": \"all_incident\", \"epsilon\": 0.1}\n]}\n");
  const CliResult b = runCli({"run", kRadial, "--config", bad});
  CHECK(b.exit_code == 2);
  CHECK(b.err.find("bad.json:2:3: error: missing required key 'C'") != std::string::npos);
}
