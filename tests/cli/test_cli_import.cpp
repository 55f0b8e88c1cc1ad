// `cedplan import` and `cedplan generate` produce files that `cedplan validate` accepts.
#include <catch2/catch.hpp>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::sourcePath;

namespace {
std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cedplan-import-" + std::to_string(::getpid()) + "-" + name)).string();
}
}  // namespace

TEST_CASE("import matpower writes a network that validates; case33bw tie lines with --include-out-of-service",
          "[cli][import]") {
  const std::string cases = sourcePath("../shared/cases/matpower/");
  REQUIRE(std::filesystem::exists(cases + "case33bw.m"));
  const std::string out = tempPath("case33bw.yaml");
  const CliResult r = runCli({"import", "matpower", cases + "case33bw.m", "--include-out-of-service", "-o", out});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("33 buses") && Catch::Contains("37 lines"));
  const CliResult v = runCli({"validate", out});
  CHECK(v.exit_code == 0);
  CHECK_THAT(v.out, Catch::Contains("ok (33 buses, 37 lines"));
  const CliResult d = runCli({"design", out});
  CHECK((d.exit_code == 0 || d.exit_code == 1));  // a verdict either way, never a crash
  std::filesystem::remove(out);
  CHECK(runCli({"import", "matpower", cases + "nope.m", "-o", out}).exit_code == 2);
  CHECK(runCli({"import", "pandapower", cases + "case9.m", "-o", out}).exit_code == 2);
}

TEST_CASE("case33bw with storage inverters at its loads has a valid CED configuration", "[cli][import]") {
  // As imported by default its 32 load buses are passive, and Definition 6.6 allows no key line
  // at a passive bus; with --storage-at-loads 1 each load bus hosts an inverter of range +-Pd.
  const std::string out = tempPath("case33bw-storage.yaml");
  const std::string cases = sourcePath("../shared/cases/matpower/");
  const CliResult r = runCli({"import", "matpower", cases + "case33bw.m", "--include-out-of-service",
                              "--storage-at-loads", "1", "-o", out});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("33 inverters"));
  // With the angle law (--method kvl) no line can pass its pmax anywhere in the range: plain
  // droop is enough (every bound is within 2 % of its line's pmax). Without the angle law
  // (lp), loop flows are free and the proven minimum is 10 key lines.
  const CliResult d = runCli({"design", out, "--method", "kvl"});
  INFO(d.err);
  CHECK(d.exit_code == 0);
  const nlohmann::json doc = nlohmann::json::parse(d.out);
  CHECK(doc["valid"] == true);
  CHECK(doc["method"] == "kvl");
  CHECK(doc["key_lines"].empty());
  CHECK(cedplan::testing::schemaViolations(doc, "design.schema.json").empty());
  const CliResult lp = runCli({"search", out, "--mode", "minimal", "--method", "lp", "--deployable"});
  INFO(lp.err);
  CHECK(lp.exit_code == 0);
  const nlohmann::json lp_doc = nlohmann::json::parse(lp.out);
  CHECK(lp_doc["method"] == "lp");
  CHECK(lp_doc["proven"] == true);
  CHECK(lp_doc["minimum_size"] == 10);  // the proven lp minimum of case33bw (docs/performance.md)
  const CliResult passive = runCli({"design", out + ".passive"});
  CHECK(passive.exit_code == 2);  // no such file
  std::filesystem::remove(out);
}

TEST_CASE("import cigre mv writes a network that validates", "[cli][import]") {
  const std::string out = tempPath("cigre-mv.yaml");
  const CliResult r = runCli({"import", "cigre", sourcePath("../shared/cases/cigre/mv"), "--slack-as-infinite", "-o", out});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(runCli({"validate", out}).exit_code == 0);
  std::filesystem::remove(out);
}

TEST_CASE("generate writes valid networks, one path per line, usable as a batch list", "[cli][generate]") {
  const std::string dir = tempPath("gen");
  const CliResult r = runCli({"generate", "--buses", "12", "--extra-lines", "2", "--count", "3", "--seed", "5", "-o", dir});
  REQUIRE(r.exit_code == 0);
  std::istringstream lines(r.out);
  std::vector<std::string> args{"validate"};
  for (std::string path; std::getline(lines, path);) args.push_back(path);
  REQUIRE(args.size() == 4);
  CHECK_THAT(args[1], Catch::EndsWith("generated-5.yaml"));
  const CliResult v = runCli(args);
  CHECK(v.exit_code == 0);
  CHECK_THAT(v.out, Catch::Contains("ok (12 buses, 13 lines"));
  CHECK(runCli({"generate", "--buses", "4", "--extra-lines", "9", "-o", dir}).exit_code == 2);
  std::filesystem::remove_all(dir);
}

TEST_CASE("import: the global input limits bound the source read and the network written", "[cli][import]") {
  // Issue 15 item 5: importer sizes tied to --max-input-size and --max-buses / --max-lines.
  const std::string case118 = sourcePath("../shared/cases/matpower/case118.m");
  const cedplan::testing::ScratchDir dir("import-limits");
  const std::string out = dir / "net.yaml";
  const CliResult small = runCli({"--max-input-size", "1K", "import", "matpower", case118, "-o", out});
  CHECK(small.exit_code == 2);
  CHECK_THAT(small.err, Catch::Contains("file too large") && Catch::Contains("at most 1024 bytes"));
  const CliResult few = runCli({"--max-buses", "50", "import", "matpower", case118, "-o", out});
  CHECK(few.exit_code == 2);
  CHECK_THAT(few.err, Catch::Contains("the imported network has 118 buses") && Catch::Contains("--max-buses"));
  const CliResult lines = runCli({"--max-lines", "100", "import", "matpower", case118, "-o", out});
  CHECK(lines.exit_code == 2);
  CHECK_THAT(lines.err, Catch::Contains("the imported network has 179 lines"));
  CHECK_FALSE(std::filesystem::exists(out));
  const CliResult cigre = runCli({"--max-input-size", "100", "import", "cigre", sourcePath("../shared/cases/cigre/mv"), "-o", out});
  CHECK(cigre.exit_code == 2);
  CHECK_THAT(cigre.err, Catch::Contains("buses.csv") && Catch::Contains("file too large"));
  const CliResult ok = runCli({"import", "matpower", case118, "-o", out});
  CHECK(ok.exit_code == 0);
}
