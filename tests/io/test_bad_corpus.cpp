// tests/data/bad: one defect per file; manifest.tsv says where and what each must report.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cedplan/io/network_loader.hpp"

namespace {

const std::filesystem::path kBadDir = std::filesystem::path(CEDPLAN_SOURCE_DIR) / "tests" / "data" / "bad";

struct ManifestEntry {
  std::string file;
  int line = 0;
  std::string substring;
};

std::vector<ManifestEntry> readManifest() {
  std::ifstream input(kBadDir / "manifest.tsv");
  REQUIRE(input);
  std::vector<ManifestEntry> entries;
  std::string row;
  while (std::getline(input, row)) {
    if (row.empty() || row.front() == '#') continue;
    const auto tab1 = row.find('\t');
    const auto tab2 = row.find('\t', tab1 + 1);
    REQUIRE(tab1 != std::string::npos);
    REQUIRE(tab2 != std::string::npos);
    entries.push_back({row.substr(0, tab1), std::stoi(row.substr(tab1 + 1, tab2 - tab1 - 1)), row.substr(tab2 + 1)});
  }
  return entries;
}

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream input(path, std::ios::binary);
  REQUIRE(input);
  return {std::istreambuf_iterator<char>(input), {}};
}

}  // namespace

TEST_CASE("bad corpus: every file fails with the expected located message", "[io][bad]") {
  const std::vector<ManifestEntry> entries = readManifest();
  REQUIRE(entries.size() >= 30);
  const std::regex format(R"(^[^:]+:[0-9]+:[0-9]+: error: .+ \(key '[^']*'\): .+)");
  for (const ManifestEntry& entry : entries) {
    DYNAMIC_SECTION(entry.file) {
      const std::string display = "tests/data/bad/" + entry.file;
      const cedplan::LoadResult result = cedplan::parseNetwork(readBytes(kBadDir / entry.file), display);
      REQUIRE_FALSE(result.ok());
      const auto& diagnostics = std::get<std::vector<cedplan::Diagnostic>>(result.value);
      REQUIRE_FALSE(diagnostics.empty());
      bool found = false;
      for (const cedplan::Diagnostic& d : diagnostics) {
        const std::string message = d.format();
        INFO(message);
        CHECK(std::regex_search(message, format));
        CHECK(d.file == display);
        CHECK(message.find("internal error") == std::string::npos);
        found = found || (d.line == entry.line && message.find(entry.substring) != std::string::npos);
      }
      if (!found)
        for (const cedplan::Diagnostic& d : diagnostics) UNSCOPED_INFO(d.format());
      INFO("expected line " << entry.line << " and '" << entry.substring << "'");
      CHECK(found);
    }
  }
}

TEST_CASE("bad corpus: every file is listed in the manifest once", "[io][bad]") {
  std::set<std::string> listed;
  for (const ManifestEntry& entry : readManifest()) CHECK(listed.insert(entry.file).second);
  for (const auto& file : std::filesystem::directory_iterator(kBadDir)) {
    const std::string name = file.path().filename().string();
    if (name == "manifest.tsv") continue;
    INFO(name);
    CHECK(listed.count(name) == 1);
  }
}
