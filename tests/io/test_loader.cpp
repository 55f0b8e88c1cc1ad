// parseNetwork / readNetworkFile / loadNetwork behaviour beyond the examples and the bad corpus.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "cedplan/io/network_loader.hpp"

namespace {

using cedplan::Diagnostic;
using cedplan::Network;

const std::string kTwoBuses = R"(cedplan: 1
name: two buses
buses:
  - {id: a, kind: inverter, R: 0.5, pg_min: -1, pg_max: 1, pl_max: 1}
  - {id: b, kind: infinite}
lines:
  - {from: a, to: b, B: 2, pmax: 1}
)";

Network parseOk(const std::string& text) {
  const cedplan::LoadResult result = cedplan::parseNetwork(text, "test.yaml");
  if (!result.ok())
    for (const Diagnostic& d : std::get<std::vector<Diagnostic>>(result.value)) UNSCOPED_INFO(d.format());
  REQUIRE(result.ok());
  return std::get<Network>(result.value);
}

std::vector<Diagnostic> parseFail(const std::string& text) {
  const cedplan::LoadResult result = cedplan::parseNetwork(text, "test.yaml");
  REQUIRE_FALSE(result.ok());
  return std::get<std::vector<Diagnostic>>(result.value);
}

bool anyContains(const std::vector<Diagnostic>& diagnostics, const std::string& text) {
  for (const Diagnostic& d : diagnostics)
    if (d.format().find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("defaults: V = 1, D_load = 0, G = 0, line id <from>-<to>, infinite bus has unbounded generation",
          "[io][loader]") {
  const Network network = parseOk(kTwoBuses);
  REQUIRE(network.numBuses() == 2);
  const cedplan::Bus& inverter = network.buses()[0];
  CHECK(inverter.voltage == 1.0);
  CHECK(inverter.load_damping == 0.0);
  const cedplan::Bus& grid = network.buses()[1];
  CHECK(grid.kind == cedplan::BusKind::Infinite);
  CHECK(grid.pg_min == -std::numeric_limits<double>::infinity());
  CHECK(grid.pg_max == std::numeric_limits<double>::infinity());
  CHECK(grid.pl_max == 0.0);
  REQUIRE(network.numLines() == 1);
  CHECK(network.lines()[0].id == "a-b");
  CHECK(network.lines()[0].conductance == 0.0);
  CHECK(network.scenarios().empty());
}

TEST_CASE("integer bus ids are kept as their decimal text; quoted and plain 1 are the same id", "[io][loader]") {
  const Network network = parseOk(R"(cedplan: 1
buses:
  - {id: 01, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
  - {id: "2", kind: network, D_load: 0.1, pl_max: 1}
lines:
  - {from: "1", to: 2, B: 2, pmax: 1, id: feeder, G: 0.1}
)");
  CHECK(network.buses()[0].id == "1");
  CHECK(network.buses()[1].id == "2");
  CHECK(network.lines()[0].id == "feeder");
  CHECK(network.lines()[0].conductance == 0.1);
  CHECK(network.name().empty());
}

TEST_CASE("scenario steps and injections keep the file's order", "[io][loader]") {
  const Network network = parseOk(kTwoBuses + R"(scenarios:
  - name: s
    duration: 10
    initial: {pload: {b: 0.5, a: 0.25}}
    steps:
      - {at: 2, pref: {a: 1}}
      - {at: 2, pload: {a: 0}}
      - {at: 10}
)");
  REQUIRE(network.scenarios().size() == 1);
  const cedplan::Scenario& s = network.scenarios()[0];
  REQUIRE(s.initial.pload.size() == 2);
  CHECK(s.initial.pload[0].first.value() == 1);
  CHECK(s.initial.pload[1].first.value() == 0);
  CHECK(s.initial.pref.empty());
  REQUIRE(s.steps.size() == 3);
  CHECK(s.steps[0].at == 2.0);
  CHECK(s.steps[2].at == 10.0);
}

TEST_CASE("ordinary anchors and aliases are accepted", "[io][loader]") {
  const Network network = parseOk(R"(cedplan: 1
buses:
  - {id: 1, kind: inverter, R: &droop 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
  - {id: 2, kind: inverter, R: *droop, pg_min: 0, pg_max: 1, pl_max: 1}
lines:
  - {from: 1, to: 2, B: 2.0, pmax: 1}
)");
  CHECK(network.buses()[1].droop_gain == 0.5);
}

TEST_CASE("three independent errors are all reported, in file order", "[io][loader]") {
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
buses:
  - {id: 1, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
  - {id: 2, kind: inverter, R: -0.5, pg_min: 0, pg_max: 1, pl_max: 1}
  - {id: 3, kind: network, D_load: 0.1, pl_max: 1}
lines:
  - {from: 1, to: 2, B: abc, pmax: 1}
  - {from: 2, to: 3, B: 1.0, pmax: 1.0}
)");
  for (const Diagnostic& d : diagnostics) UNSCOPED_INFO(d.format());
  REQUIRE(diagnostics.size() == 3);
  CHECK(diagnostics[0].line == 4);  // semantic: R < 0
  CHECK(diagnostics[0].key == "buses[1].R");
  CHECK(diagnostics[1].line == 7);  // schema: wrong type
  CHECK(diagnostics[1].key == "lines[0].B");
  CHECK(diagnostics[2].line == 8);  // semantic: pmax = C
  CHECK(diagnostics[2].key == "lines[1].pmax");
}

TEST_CASE("semantic checks skip elements that already have schema errors", "[io][loader]") {
  // pg_min missing: no extra "pg_min > pg_max" from a defaulted value.
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
buses:
  - {id: 1, kind: inverter, R: 0.5, pg_max: -1, pl_max: 1}
  - {id: 2, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
lines:
  - {from: 1, to: 2, B: 2.0, pmax: 1}
)");
  REQUIRE(diagnostics.size() == 1);
  CHECK(diagnostics[0].what.find("missing required key 'pg_min'") != std::string::npos);
}

TEST_CASE("a dangling reference does not also report a disconnected network", "[io][loader]") {
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
buses:
  - {id: 1, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
  - {id: 2, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
lines:
  - {from: 1, to: 20, B: 2.0, pmax: 1}
)");
  REQUIRE(diagnostics.size() == 1);
  CHECK(diagnostics[0].key == "lines[0].to");
  CHECK(diagnostics[0].line == 6);
}

TEST_CASE("non-finite numbers never reach the model", "[io][loader]") {
  for (const char* value : {".nan", ".inf", "-.inf", ".NaN", "+.Inf", "1e999"}) {
    INFO(value);
    const std::vector<Diagnostic> diagnostics =
        parseFail(kTwoBuses + "scenarios:\n  - {name: s, duration: 1, initial: {pref: {a: " + value + "}}}\n");
    CHECK(anyContains(diagnostics, "is not a finite number"));
  }
}

TEST_CASE("YAML 1.2 core schema: yes/no/on/off are strings, not booleans", "[io][loader]") {
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
name: yes
buses:
  - {id: on, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: yes}
lines: []
)");
  REQUIRE(diagnostics.size() == 1);  // name and id are fine as strings; pl_max is not a number
  CHECK(diagnostics[0].key == "buses[0].pl_max");
  CHECK(diagnostics[0].expected == "expected a number, got string \"yes\"");
}

TEST_CASE("merge keys are not part of YAML 1.2: '<<' is an unknown key", "[io][loader]") {
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
buses:
  - &base {id: 1, kind: inverter, R: 0.5, pg_min: 0, pg_max: 1, pl_max: 1}
  - {<<: *base, id: 2}
lines: []
)");
  CHECK(anyContains(diagnostics, "unknown key '<<'"));
}

TEST_CASE("an oversized text is a diagnostic, not an allocation spree", "[io][loader]") {
  const std::string huge(std::size_t{64} * 1024 * 1024 + 1, ' ');
  const std::vector<Diagnostic> diagnostics = parseFail(huge);
  REQUIRE(diagnostics.size() == 1);
  CHECK(diagnostics[0].what.find("file too large") != std::string::npos);
}

TEST_CASE("readNetworkFile reports a missing file or a directory as a diagnostic", "[io][loader]") {
  const cedplan::LoadResult missing = cedplan::readNetworkFile("/nonexistent/dir/net.yaml");
  REQUIRE_FALSE(missing.ok());
  const auto& d = std::get<std::vector<Diagnostic>>(missing.value);
  REQUIRE(d.size() == 1);
  CHECK(d[0].file == "/nonexistent/dir/net.yaml");
  CHECK(d[0].format().find("cannot open the file") != std::string::npos);

  const cedplan::LoadResult directory = cedplan::readNetworkFile(std::filesystem::temp_directory_path());
  REQUIRE_FALSE(directory.ok());
  CHECK(anyContains(std::get<std::vector<Diagnostic>>(directory.value), "directory"));
}

TEST_CASE("loadNetwork throws InputError with the diagnostics", "[io][loader]") {
  const std::filesystem::path bad =
      std::filesystem::path(CEDPLAN_SOURCE_DIR) / "tests" / "data" / "bad" / "unknown_key_bus.yaml";
  try {
    (void)cedplan::loadNetwork(bad);
    FAIL("no exception");
  } catch (const cedplan::InputError& e) {
    REQUIRE_FALSE(e.diagnostics().empty());
    CHECK(std::string(e.what()).find("unknown key 'Rr'") != std::string::npos);
  }
}

TEST_CASE("parseNetwork never throws on arbitrary bytes", "[io][loader]") {
  std::uint64_t state = 12345;
  const std::string alphabet = "{}[]:,-&*!|>'\"#%@ \n\tab01.~?";
  for (int round = 0; round < 300; ++round) {
    std::string text = round % 2 == 0 ? kTwoBuses : std::string();
    const int length = 1 + round % 60;
    for (int i = 0; i < length; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const std::size_t at = text.empty() ? 0 : (state >> 33) % text.size();
      text.insert(at, 1, alphabet[(state >> 20) % alphabet.size()]);
    }
    CHECK_NOTHROW((void)cedplan::parseNetwork(text, "fuzz.yaml"));
  }
}

TEST_CASE("an infinite bus is told that pg_min is not its key, even when the value is -.inf", "[io][loader]") {
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
buses: [{id: 1, kind: infinite, pg_min: -.inf}]
lines: []
)");
  CHECK(anyContains(diagnostics, "key 'pg_min' is not allowed at a bus of kind 'infinite'"));
  CHECK(anyContains(diagnostics, "is not a finite number"));
}
