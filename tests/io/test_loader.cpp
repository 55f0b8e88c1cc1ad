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
    initial: {pload: {b: 0, a: 0.25}}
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

namespace {

// kTwoBuses (a: P_Ref in [-1, 1], P0_L in [0, 1]; b infinite, pl_max 0) with one scenario.
std::string withScenario(const std::string& initial, const std::string& step) {
  return kTwoBuses + "scenarios:\n  - name: peak\n    duration: 10\n    initial: " + initial +
         "\n    steps:\n      - " + step + "\n";
}

}  // namespace

TEST_CASE("a scenario input outside its range is refused, located at the value", "[io][loader][range]") {
  // Line 11 is `    initial: {pref: {a: 1.8}}`: the value 1.8 starts at column 25.
  const std::vector<Diagnostic> initial =
      parseFail(withScenario("{pref: {a: 1.8}}", "{at: 1, pload: {a: 0.5}}"));
  REQUIRE(initial.size() == 1);
  CHECK(
      initial[0].format() ==
      "test.yaml:11:25: error: scenario 'peak': initial pref of bus 'a' = 1.8 lies outside its range [-1, 1] "
      "(key 'scenarios[0].initial.pref.a'): pg_min <= pref <= pg_max at the bus (the expected operating "
      "range, "
      "SPEC §3); --allow-outside-range runs the scenario anyway, marked outside_range");
  // Line 13 is `      - {at: 1, pload: {a: -0.5}}`: the value starts at column 28.
  const std::vector<Diagnostic> step =
      parseFail(withScenario("{pref: {a: 0.5}}", "{at: 1, pload: {a: -0.5}}"));
  REQUIRE(step.size() == 1);
  CHECK(step[0].line == 13);
  CHECK(step[0].column == 28);
  CHECK(step[0].key == "scenarios[0].steps[0].pload.a");
  CHECK(step[0].what ==
        "scenario 'peak': pload of bus 'a' = -0.5 at step 1 (t = 1 s) lies outside its range [0, 1]");
  // Both, and a load at the infinite bus (pl_max 0): every one reported, in file order.
  const std::vector<Diagnostic> three =
      parseFail(withScenario("{pref: {a: -1.25}, pload: {b: 0.5}}", "{at: 1, pref: {a: 1.5}}"));
  for (const Diagnostic& d : three) UNSCOPED_INFO(d.format());
  REQUIRE(three.size() == 3);
  CHECK(three[0].key == "scenarios[0].initial.pref.a");
  CHECK(three[1].key == "scenarios[0].initial.pload.b");
  CHECK(three[1].what.find("[0, 0]") != std::string::npos);
  CHECK(three[2].key == "scenarios[0].steps[0].pref.a");
}

TEST_CASE("values at the bounds of the range are accepted", "[io][loader][range]") {
  const Network network = parseOk(withScenario("{pref: {a: -1.0, b: 12.5}, pload: {a: 1.0, b: 0.0}}",
                                               "{at: 10, pref: {a: 1}, pload: {a: 0}}"));
  CHECK(network.scenarios().size() == 1);
}

TEST_CASE("OutsideRange::Allow: the network loads, each value outside is a located warning",
          "[io][loader][range]") {
  const std::string text = withScenario("{pref: {a: 1.8}}", "{at: 1, pload: {a: 1.5}}");
  const cedplan::LoadResult result =
      cedplan::parseNetwork(text, "test.yaml", {}, cedplan::OutsideRange::Allow);
  REQUIRE(result.ok());
  REQUIRE(result.warnings.size() == 2);
  CHECK(result.warnings[0].severity == Diagnostic::Severity::Warning);
  CHECK(result.warnings[0].format() ==
        "test.yaml:11:25: warning: scenario 'peak': initial pref of bus 'a' = 1.8 lies outside its range "
        "[-1, 1] "
        "(key 'scenarios[0].initial.pref.a'): pg_min <= pref <= pg_max at the bus (the expected operating "
        "range, "
        "SPEC §3); run anyway (--allow-outside-range): the scenario is marked outside_range in the reports");
  CHECK(result.warnings[1].line == 13);
  CHECK(result.warnings[1].key == "scenarios[0].steps[0].pload.a");
  const Network& network = std::get<Network>(result.value);
  REQUIRE(network.scenarios().size() == 1);
  CHECK(network.scenarios()[0].initial.pref[0].second == 1.8);  // loaded as written
  // Other errors still fail the file; the warnings come with them.
  const cedplan::LoadResult broken =
      cedplan::parseNetwork(withScenario("{pref: {a: 1.8}}", "{at: 11, pload: {a: 0.5}}"), "test.yaml", {},
                            cedplan::OutsideRange::Allow);
  REQUIRE_FALSE(broken.ok());
  CHECK(anyContains(std::get<std::vector<Diagnostic>>(broken.value), "lies outside [0, 10] s"));
  CHECK(broken.warnings.size() == 1);
}

TEST_CASE("an initial value not named is 0: outside a constant source's range, located at 'initial'",
          "[io][loader][range]") {
  const std::vector<Diagnostic> diagnostics = parseFail(R"(cedplan: 1
buses:
  - {id: a, kind: inverter, R: 0.5, pg_min: -1, pg_max: 1, pl_max: 1}
  - {id: pv, kind: network, D_load: 0.01, pg_min: 0.4, pg_max: 0.4, pl_max: 0}
lines:
  - {from: a, to: pv, B: 2, pmax: 1}
scenarios:
  - name: s
    duration: 10
    initial: {pload: {a: 0.4}}
)");
  REQUIRE(diagnostics.size() == 1);
  CHECK(diagnostics[0].line == 10);
  CHECK(diagnostics[0].column == 5);  // the key 'initial': the value would go under it
  CHECK(diagnostics[0].key == "scenarios[0].initial.pref.pv");
  CHECK(diagnostics[0].what ==
        "scenario 's': initial pref of bus 'pv' = 0 (not named, so 0) lies outside its range [0.4, 0.4]");
}

TEST_CASE("no range problem against a bus whose own range has an error (its value is not known)",
          "[io][loader][range]") {
  for (const char* pg_max : {".inf", "abc"}) {
    INFO(pg_max);
    const std::vector<Diagnostic> diagnostics = parseFail(std::string(R"(cedplan: 1
buses:
  - {id: a, kind: inverter, R: 0.5, pg_min: 0, pg_max: )") +
                                                          pg_max + R"(, pl_max: 1}
  - {id: b, kind: infinite}
lines:
  - {from: a, to: b, B: 2, pmax: 1}
scenarios:
  - name: s
    duration: 10
    initial: {pref: {a: 0.5}}
)");
    for (const Diagnostic& d : diagnostics) UNSCOPED_INFO(d.format());
    REQUIRE(diagnostics.size() == 1);
    CHECK(diagnostics[0].key == "buses[0].pg_max");
  }
}
