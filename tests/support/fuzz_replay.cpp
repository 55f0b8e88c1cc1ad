#include "support/fuzz_replay.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <iterator>
#include <set>

namespace cedplan::testing {

namespace {

std::filesystem::path targetDir(std::string_view target) {
  return std::filesystem::path(CEDPLAN_SOURCE_DIR) / "tests" / "data" / "fuzz" / std::string(target);
}

fuzzing::Outcome parseOutcome(const std::string& text) {
  for (const fuzzing::Outcome outcome : {fuzzing::Outcome::Accepted, fuzzing::Outcome::Rejected,
                                         fuzzing::Outcome::Skipped, fuzzing::Outcome::NumericalError})
    if (text == fuzzing::toString(outcome)) return outcome;
  FAIL("manifest.tsv: unknown outcome '" << text << "'");
  return fuzzing::Outcome::Rejected;
}

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream input(path, std::ios::binary);
  REQUIRE(input);
  return {std::istreambuf_iterator<char>(input), {}};
}

}  // namespace

std::vector<FuzzRegression> fuzzRegressions(std::string_view target) {
  const std::filesystem::path dir = targetDir(target);
  std::ifstream manifest(dir / "manifest.tsv");
  REQUIRE(manifest);
  std::vector<FuzzRegression> rows;
  std::set<std::string> listed;
  std::string row;
  while (std::getline(manifest, row)) {
    if (row.empty() || row.front() == '#') continue;
    const auto tab1 = row.find('\t');
    const auto tab2 = row.find('\t', tab1 + 1);
    INFO("manifest.tsv row: " << row);
    REQUIRE(tab1 != std::string::npos);
    REQUIRE(tab2 != std::string::npos);
    const std::string file = row.substr(0, tab1);
    REQUIRE(listed.insert(file).second);
    rows.push_back({dir / file, parseOutcome(row.substr(tab1 + 1, tab2 - tab1 - 1)), row.substr(tab2 + 1)});
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    INFO("not listed in " << (dir / "manifest.tsv").string() << ": " << name);
    CHECK((name == "manifest.tsv" || listed.count(name) == 1));
  }
  return rows;
}

void replayFuzzRegressions(std::string_view target, fuzzing::Outcome (*entry)(std::string_view)) {
  const std::vector<FuzzRegression> rows = fuzzRegressions(target);
  REQUIRE(rows.size() >= 2);
  for (const FuzzRegression& regression : rows) {
    DYNAMIC_SECTION(regression.file.filename().string()) {
      INFO(regression.note);
      const std::string bytes = readBytes(regression.file);
      fuzzing::Outcome outcome = fuzzing::Outcome::Rejected;
      const auto start = std::chrono::steady_clock::now();
      REQUIRE_NOTHROW(outcome = entry(bytes));
      const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
      CHECK(std::string(fuzzing::toString(outcome)) == fuzzing::toString(regression.expected));
      CHECK(elapsed.count() < kFuzzReplayTimeLimitS);
    }
  }
}

}  // namespace cedplan::testing
