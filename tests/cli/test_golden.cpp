// Regression: each case of scripts/golden-cases.txt against tests/data/golden (SPEC §11 outputs).
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/json_compare.hpp"
#include "support/json_schema.hpp"
#include "support/run_cli.hpp"

using namespace cedplan::testing;

TEST_CASE("outputs on the examples match the reviewed goldens", "[cli][golden]") {
  std::ifstream cases(sourcePath("scripts/golden-cases.txt"));
  REQUIRE(cases);
  std::string row;
  int compared = 0;
  while (std::getline(cases, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::istringstream fields(row);
    std::string example, name, word;
    fields >> example >> name;
    std::vector<std::string> args;
    while (fields >> word) args.push_back(word);
    if (args.empty()) args.push_back(name);
    args.insert(args.begin() + 1, sourcePath("examples/" + example + ".yaml"));
    const CliResult r = runCli(args);
    INFO(example << " " << name << ": " << r.err);
    CHECK((r.exit_code == 0 || (r.exit_code == 1 && args[0] == "design")));
    std::ifstream golden_file(sourcePath("tests/data/golden/" + example + "." + name + ".json"));
    REQUIRE(golden_file);
    const nlohmann::json golden = nlohmann::json::parse(golden_file);
    const nlohmann::json actual = nlohmann::json::parse(r.out);
    const auto differences = jsonDifferences(golden, actual, 1e-9);
    for (const std::string& d : differences) INFO(d);
    CHECK(differences.empty());
    CHECK(schemaViolations(actual, args[0] + ".schema.json").empty());
    ++compared;
  }
  CHECK(compared >= 10);
}
