// Output and resource safety (issue 15, items 4 and 5): user errors are not internal errors, and
// reading an input is bounded. A number beyond a double in a JSON input, a gamma_max that
// overflows, a hand-edited run report and an endless input (a /dev/zero-like device node made in
// a ScratchDir) are refused with exit 2 (or, for the design, exit 1 with the failed check).
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

namespace {

using cedplan::testing::CliResult;
using cedplan::testing::readFileBytes;
using cedplan::testing::runCli;
using cedplan::testing::ScratchDir;
using cedplan::testing::sourcePath;
using json = nlohmann::ordered_json;

const std::string kRadial = sourcePath("examples/six_bus_radial.yaml");
const std::string kGrid = sourcePath("examples/grid_tied3.yaml");

// The first "key": <number> of the text with its number replaced by `value`.
std::string withNumber(const std::string& text, const std::string& key, const std::string& value) {
  return std::regex_replace(text, std::regex("\"" + key + "\": [-0-9.eE+]+"), "\"" + key + "\": " + value,
                            std::regex_constants::format_first_only);
}

}  // namespace

TEST_CASE("input safety: 1e400 in a --config or report JSON is invalid input (exit 2), not an internal error",
          "[cli][input]") {
  const ScratchDir dir("in-overflow");
  REQUIRE(runCli({"design", kRadial, "-o", dir / "cfg.json"}).exit_code == 0);
  const std::string config = dir.write("huge.json", withNumber(readFileBytes(dir / "cfg.json"), "epsilon", "1e400"));
  REQUIRE(config != readFileBytes(dir / "cfg.json"));
  const CliResult s = runCli({"simulate", kRadial, "--config", config, "--scenario", "load-shift-to-bus-4"});
  CHECK(s.exit_code == 2);
  CHECK_THAT(s.err, Catch::Contains("huge.json") && Catch::Contains("out of the range of a double"));
  CHECK_THAT(s.err, !Catch::Contains("internal error"));

  const std::string report = dir.write("report.json", "{\"command\": \"run\", \"verdict\": {\"scenarios\": 1e400}}\n");
  const CliResult r = runCli({"report", report});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("report.json: not a JSON document") && Catch::Contains("1e400"));
}

TEST_CASE("input safety: a gamma_margin whose gamma_max overflows is not a valid design", "[cli][input]") {
  const CliResult r = runCli({"design", kRadial, "--gamma-margin", "1e308"});
  CHECK(r.exit_code == 1);
  const json doc = json::parse(r.out);
  CHECK(doc["valid"] == false);
  bool overflow_reported = false;
  for (const json& check : doc["checks"])
    if (check["name"] == "definition_6_7") {
      CHECK(check["pass"] == false);
      overflow_reported = check["detail"].get<std::string>().find("is not a finite number") != std::string::npos;
    }
  CHECK(overflow_reported);
  CHECK_THAT(r.err, Catch::Contains("no valid configuration"));
}

TEST_CASE("input safety: report refuses a run report whose verdict contradicts its scenarios", "[cli][input]") {
  const ScratchDir dir("in-verdict");
  const std::string good = dir / "run.json";
  REQUIRE(runCli({"run", kGrid, "--samples", "3", "-o", good}).exit_code == 0);
  json doc = json::parse(readFileBytes(good));
  REQUIRE(doc["verdict"]["ced_failures"] == 0);
  REQUIRE(runCli({"report", good, "-o", dir / "run.html"}).exit_code == 0);  // the real one renders

  SECTION("a scenario that failed under CED, the verdict left as it was") {
    doc["scenarios"][0]["ced"]["synchronized"] = false;
    const std::string edited = dir.write("edited.json", doc.dump(2));
    const CliResult r = runCli({"report", edited});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("an inconsistent `cedplan run` report") &&
                          Catch::Contains("the verdict counts 0 CED failures"));
    CHECK(r.out.empty());
  }
  SECTION("needs_larger_ced_rating turned into valid") {
    doc["verdict"]["status"] = "valid";
    doc["verdict"]["valid"] = true;
    const CliResult r = runCli({"report", dir.write("valid.json", doc.dump(2))});
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("needs a larger rating"));
  }
}

TEST_CASE("input safety: --config and report read at most --max-input-size bytes of any file", "[cli][input]") {
  const ScratchDir dir("in-endless");
  const std::string zero = dir / "zero";
  REQUIRE(::mknod(zero.c_str(), S_IFCHR | 0444, makedev(1, 5)) == 0);  // what /dev/zero is: endless
  const CliResult s = runCli({"simulate", kRadial, "--config", zero, "--scenario", "load-shift-to-bus-4"});
  CHECK(s.exit_code == 2);
  CHECK_THAT(s.err, Catch::Contains("file too large (more than 67108864 bytes"));
  const CliResult r = runCli({"--max-input-size", "1K", "report", zero});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("file too large (more than 1024 bytes"));
  const std::string big = dir.write("big.json", "{\"command\": \"run\"" + std::string(4096, ' ') + "}\n");
  const CliResult b = runCli({"report", big, "--max-input-size", "1K"});
  CHECK(b.exit_code == 2);
  CHECK_THAT(b.err, Catch::Contains("big.json: file too large"));
}

TEST_CASE("input safety: batch -j 3000 beyond what the system allows is exit 2 with the reason", "[cli][input]") {
#if CEDPLAN_SANITIZED_BUILD
  // AddressSanitizer reserves terabytes of shadow address space at start, so no address-space
  // limit can be set on a sanitized binary; the plain build (scripts/test.sh) runs this test.
  WARN("skipped in the sanitizer build: an address-space limit stops ASan itself");
  return;
#endif
  const ScratchDir dir("in-threads");
  std::string list;
  for (int i = 0; i < 3000; ++i) list += kRadial + "\n";
  cedplan::testing::CliChildSetup limited;
  limited.max_address_space = std::uint64_t{1} << 30;  // 1 GiB: room for about a hundred 8 MiB thread stacks
  const CliResult r = runCli({"batch", "--list", dir.write("list.txt", list), "-j", "3000", "-o", dir / "out.jsonl"},
                             limited);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::StartsWith("cedplan: error: cannot start 3000 threads") &&
                        Catch::Contains("give fewer workers (-j, --threads)"));
  CHECK_FALSE(std::filesystem::exists(dir / "out.jsonl"));  // refused before OUT is touched
}
