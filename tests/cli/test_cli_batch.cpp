// `cedplan batch`: a header line, then one line per input, errors isolated, resumable, shardable,
// deterministic; it only appends to its own files, with the same options, and redoes changed inputs.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::readFileBytes;
using cedplan::testing::ScratchDir;
using cedplan::testing::writeFileBytes;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::sourcePath;
using nlohmann::json;

namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cedplan-batch-" + std::to_string(::getpid()) + "-" + name)).string();
}

std::vector<std::string> inputs() {
  return {sourcePath("examples/six_bus_radial.yaml"), sourcePath("tests/data/bad/nan_value.yaml"),
          sourcePath("examples/grid_tied3.yaml"), sourcePath("examples/six_bus_meshed.yaml"),
          sourcePath("examples/star6.yaml"), sourcePath("tests/data/bad/binary_garbage.bin")};
}

std::string listFile() {
  const std::string path = tempPath("list.txt");
  std::ofstream out(path);
  for (const std::string& f : inputs()) out << f << "\n";
  return path;
}

// The rows of a batch output, after its header line (which is checked).
std::vector<json> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<json> rows;
  std::string header;
  REQUIRE(std::getline(in, header));
  const json parsed = json::parse(header);
  CHECK(parsed["cedplan_batch"] == 1);
  CHECK(parsed["options_digest"].get<std::string>().rfind("fnv1a64:", 0) == 0);
  for (std::string line; std::getline(in, line);) rows.push_back(json::parse(line));
  return rows;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("batch writes one line per input; bad files are error lines, not a stopped batch", "[cli][batch]") {
  const std::string out = tempPath("out.jsonl");
  std::filesystem::remove(out);
  const CliResult r = runCli({"batch", "--list", listFile(), "-j", "2", "-o", out});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<json> rows = readLines(out);
  REQUIRE(rows.size() == inputs().size());
  for (std::size_t i = 0; i < rows.size(); ++i) CHECK(rows[i]["file"] == inputs()[i]);  // input order
  for (const json& row : rows) CHECK(row["input_hash"].get<std::string>().size() == 24);
  // A valid design is ok only within every rating (issue 11): six-bus radial and grid_tied3 need a
  // larger CED rating by their worst-case duty bound, star6 needs no CED at all.
  CHECK(rows[0]["status"] == "needs_larger_ced_rating");
  CHECK(rows[0]["exit_code"] == 0);
  CHECK(rows[0]["rating_excess"].get<double>() == Approx(4.031).margin(1e-3));
  CHECK(rows[2]["status"] == "needs_larger_ced_rating");
  CHECK(rows[4]["status"] == "ok");
  CHECK(rows[4]["rating_excess"].get<double>() == 0.0);
  CHECK(rows[1]["status"] == "invalid_input");
  CHECK(rows[1]["exit_code"] == 2);
  CHECK_THAT(rows[1]["errors"][0].get<std::string>(), Catch::Contains("nan_value.yaml:"));
  CHECK(rows[3]["status"] == "no_valid_configuration");
  CHECK(rows[5]["status"] == "invalid_input");
  for (const json& row : rows)
    if (row.contains("result")) CHECK(schemaViolations(row["result"], "design.schema.json").empty());
  std::filesystem::remove(out);
}

TEST_CASE("batch resumes: finished files are skipped, a partial last line is repaired", "[cli][batch]") {
  const std::string out = tempPath("resume.jsonl");
  std::filesystem::remove(out);
  const std::vector<std::string> first_two{inputs()[0], inputs()[1]};
  REQUIRE(runCli({"batch", first_two[0], first_two[1], "-o", out}).exit_code == 0);
  REQUIRE(readLines(out).size() == 2);
  // A run killed mid-line leaves a partial line.
  { std::ofstream(out, std::ios::app) << R"({"file":"half-written)"; }
  const CliResult r = runCli({"batch", "--list", listFile(), "-o", out});
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("4 designed") && Catch::Contains("2 already in"));
  const std::vector<json> rows = readLines(out);
  REQUIRE(rows.size() == inputs().size());
  for (std::size_t i = 0; i < rows.size(); ++i) CHECK(rows[i]["file"] == inputs()[i]);
  std::filesystem::remove(out);
}

TEST_CASE("batch shards partition the inputs and -j does not change the output", "[cli][batch]") {
  const std::string one = tempPath("j1.jsonl"), two = tempPath("j2.jsonl");
  const std::string s1 = tempPath("s1.jsonl"), s2 = tempPath("s2.jsonl");
  for (const auto& p : {one, two, s1, s2}) std::filesystem::remove(p);
  const std::string list = listFile();
  REQUIRE(runCli({"batch", "--list", list, "-j", "1", "-o", one}).exit_code == 0);
  REQUIRE(runCli({"batch", "--list", list, "-j", "2", "-o", two}).exit_code == 0);
  CHECK(slurp(one) == slurp(two));
  REQUIRE(runCli({"batch", "--list", list, "--shard", "1/2", "-o", s1}).exit_code == 0);
  REQUIRE(runCli({"batch", "--list", list, "--shard", "2/2", "-o", s2}).exit_code == 0);
  const auto a = readLines(s1), b = readLines(s2);
  REQUIRE(a.size() + b.size() == inputs().size());
  CHECK(a[0]["file"] == inputs()[0]);
  CHECK(b[0]["file"] == inputs()[1]);
  CHECK(runCli({"batch", "--list", list, "--shard", "3/2", "-o", s1}).exit_code == 2);
  for (const auto& p : {one, two, s1, s2}) std::filesystem::remove(p);
}

TEST_CASE("batch -o never appends to or cuts a file that is not a batch output", "[cli][batch]") {
  const ScratchDir dir("batch-foreign");
  // No newline at the end: the old batch "repaired" it by cutting the whole file.
  const std::string notes = dir.write("notes.txt", "my notes, no final newline");
  const CliResult r = runCli({"batch", inputs()[0], "-o", notes});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("is not the output of `cedplan batch`") && Catch::Contains(notes));
  CHECK(readFileBytes(notes) == "my notes, no final newline");
  // Rows of an older cedplan (no header) are not mixed with new ones either.
  const std::string old = dir.write("old.jsonl", R"({"file":"a.yaml","status":"ok"})" "\n");
  CHECK(runCli({"batch", inputs()[0], "-o", old}).exit_code == 2);
  CHECK(readFileBytes(old) == R"({"file":"a.yaml","status":"ok"})" "\n");
}

TEST_CASE("batch -o equal to the --list file or to an input is refused", "[cli][batch]") {
  const ScratchDir dir("batch-same");
  const std::string net = dir.write("net.yaml", readFileBytes(inputs()[0]));
  const std::string list = dir.write("list.txt", net + "\n");
  const CliResult l = runCli({"batch", "--list", list, "-o", list});
  CHECK(l.exit_code == 2);
  CHECK_THAT(l.err, Catch::Contains("is the same file as --list"));
  CHECK(readFileBytes(list) == net + "\n");
  const CliResult i = runCli({"batch", net, "-o", net});
  CHECK(i.exit_code == 2);
  CHECK_THAT(i.err, Catch::Contains("is the same file as the input"));
  CHECK(readFileBytes(net) == readFileBytes(inputs()[0]));
}

TEST_CASE("batch resume with other design options is refused unless --force-resume", "[cli][batch]") {
  const ScratchDir dir("batch-options");
  const std::string out = dir / "out.jsonl";
  REQUIRE(runCli({"batch", inputs()[0], "-o", out}).exit_code == 0);
  const std::string before = readFileBytes(out);
  const CliResult r = runCli({"batch", inputs()[0], inputs()[2], "--gamma-margin", "2", "-o", out});
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("was written with other design options") && Catch::Contains("--force-resume"));
  CHECK(readFileBytes(out) == before);
  const CliResult forced = runCli({"batch", inputs()[0], inputs()[2], "--gamma-margin", "2", "--force-resume", "-o", out});
  INFO(forced.err);
  CHECK(forced.exit_code == 0);
  CHECK_THAT(forced.err, Catch::Contains("1 designed") && Catch::Contains("1 already in"));
  CHECK(readLines(out).size() == 2);
  // The same options as the first run: resumes without --force-resume.
  CHECK(runCli({"batch", inputs()[0], "-o", out}).exit_code == 0);
}

TEST_CASE("batch resume designs an input again when its file changed since its row", "[cli][batch]") {
  const ScratchDir dir("batch-changed");
  const std::string net = dir.write("net.yaml", readFileBytes(inputs()[0]));
  const std::string other = dir.write("other.yaml", readFileBytes(inputs()[2]));
  const std::string out = dir / "out.jsonl";
  REQUIRE(runCli({"batch", net, other, "-o", out}).exit_code == 0);
  REQUIRE(readLines(out)[0]["status"] == "needs_larger_ced_rating");
  writeFileBytes(net, "not: [a network\n");
  const CliResult r = runCli({"batch", net, other, "-o", out});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.err, Catch::Contains("1 row(s)") && Catch::Contains("1 designed") && Catch::Contains("1 already in"));
  const std::vector<json> rows = readLines(out);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0]["file"] == other);  // kept, in place
  CHECK(rows[1]["file"] == net);    // designed again, appended
  CHECK(rows[1]["status"] == "invalid_input");
}

namespace {

// The merge program of docs/batch.md (its ```awk block), so that the page's tool is the tested one.
std::string mergeProgramOfDocs() {
  const std::string doc = slurp(sourcePath("docs/batch.md"));
  const std::size_t start = doc.find("```awk\n");
  REQUIRE(start != std::string::npos);
  const std::size_t body = start + 7;
  const std::size_t end = doc.find("```\n", body);
  REQUIRE(end != std::string::npos);
  return doc.substr(body, end - body);
}

// Runs `command` under sh; its exit status.
int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("batch shards under GNU parallel, merged by docs/batch.md's awk, are byte-identical to one process",
          "[cli][batch]") {
  const ScratchDir dir("batch-parallel");
  const std::string d = dir.path().string();
  // 7 networks over 3 shards: shards of 3, 2 and 2 rows.
  const CliResult generated = runCli({"generate", "--buses", "10", "--extra-lines", "2", "--count", "7", "--seed", "11",
                                      "--prefix", "net", "-o", d});
  REQUIRE(generated.exit_code == 0);
  const std::string list = dir.write("nets.list", generated.out);
  const std::string merge = dir.write("merge-shards.awk", mergeProgramOfDocs());
  const std::string budget = "400";  // a counted budget: the same rows on any machine and load
  const std::string one = dir / "one.jsonl";
  REQUIRE(runCli({"batch", "--list", list, "--search-budget", budget, "-o", one}).exit_code == 0);

  const std::string binary = CEDPLAN_BINARY;
  REQUIRE(shell("parallel --will-cite -j 3 '" + binary + "' --quiet batch --list '" + list + "' --shard {}/3 --search-budget " +
                budget + " -o '" + d + "/results.{}.jsonl' ::: 1 2 3") == 0);
  const std::string shards = "'" + d + "/results.1.jsonl' '" + d + "/results.2.jsonl' '" + d + "/results.3.jsonl'";
  REQUIRE(shell("awk -v n=3 -f '" + merge + "' '" + list + "' " + shards + " > '" + d + "/merged.jsonl'") == 0);
  CHECK(readLines(dir / "results.1.jsonl").size() == 3);
  CHECK(readLines(dir / "results.3.jsonl").size() == 2);
  CHECK(readLines(one).size() == 7);
  CHECK(slurp(dir / "merged.jsonl") == slurp(one));

  SECTION("the merge refuses shards out of order, missing, or written with other options") {
    const std::string swapped = "'" + d + "/results.2.jsonl' '" + d + "/results.1.jsonl' '" + d + "/results.3.jsonl'";
    CHECK(shell("awk -v n=3 -f '" + merge + "' '" + list + "' " + swapped + " > /dev/null 2>&1") == 2);
    CHECK(shell("awk -v n=3 -f '" + merge + "' '" + list + "' '" + d + "/results.1.jsonl' '" + d +
                "/results.2.jsonl' > /dev/null 2>&1") == 2);
    REQUIRE(runCli({"batch", "--list", list, "--shard", "3/3", "--search-budget", "401", "-o", dir / "other.jsonl"})
                .exit_code == 0);
    CHECK(shell("awk -v n=3 -f '" + merge + "' '" + list + "' '" + d + "/results.1.jsonl' '" + d +
                "/results.2.jsonl' '" + d + "/other.jsonl' > /dev/null 2>&1") == 2);
  }
}
