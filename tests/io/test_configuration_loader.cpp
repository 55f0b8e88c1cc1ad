// The configuration file of `simulate/run --config` (schemas/configuration.schema.json,
// docs/file-format.md "Configuration files"): the laws, located errors, and the older forms.
#include <catch2/catch.hpp>

#include <string>

#include "cedplan/io/configuration_loader.hpp"
#include "cedplan/report/json_report.hpp"
#include "support/example_networks.hpp"
#include "support/scratch_files.hpp"

using namespace cedplan;
using namespace cedplan::testing;

namespace {

std::vector<Diagnostic> problemsOf(const ConfigurationLoad& load) {
  REQUIRE_FALSE(load.ok());
  return std::get<std::vector<Diagnostic>>(load.value);
}

bool anyProblem(const std::vector<Diagnostic>& problems, const std::string& what_part, int line) {
  for (const Diagnostic& d : problems)
    if ((d.what + " " + d.key + " " + d.expected).find(what_part) != std::string::npos && d.line == line) return true;
  return false;
}

std::string formatted(const std::vector<Diagnostic>& problems) {
  std::string out;
  for (const Diagnostic& d : problems) out += d.format() + "\n";
  return out;
}

}  // namespace

TEST_CASE("Configuration file: single_line, all_incident and droop entries", "[configuration]") {
  const Network net = sixBusRadial();
  const ScratchDir dir("cfg");
  const std::string path = dir.write("cfg.json", R"({"control": [
    {"bus": "3", "law": "all_incident", "epsilon": 0.1, "C": 0.1},
    {"bus": 4, "law": "single_line", "line": "3-4", "gamma_max": 5.5, "epsilon": 0.2},
    {"bus": "5", "law": "droop"}
  ]})");
  const ConfigurationLoad load = readConfigurationFile(path, net);
  INFO((load.ok() ? std::string() : formatted(std::get<std::vector<Diagnostic>>(load.value))));
  REQUIRE(load.ok());
  const ControlConfiguration& c = std::get<ControlConfiguration>(load.value);
  REQUIRE(c.ced.size() == 2);  // droop: as if not listed
  CHECK(c.ced[0].law == CedLaw::AllIncident);
  CHECK(net.bus(c.ced[0].bus).id == "3");
  CHECK(c.ced[0].epsilon == 0.1);
  CHECK(c.ced[0].barrier_c == 0.1);
  CHECK(enforcedLines(net, c.ced[0]).size() == 3);  // 1-3, 2-3, 3-4
  CHECK(c.ced[1].law == CedLaw::SingleLine);
  CHECK(net.bus(c.ced[1].bus).id == "4");
  CHECK(net.line(c.ced[1].line).id == "3-4");
  CHECK(c.ced[1].gamma_max == 5.5);
  CHECK(c.ced[1].epsilon == 0.2);
}

TEST_CASE("Configuration file: schema errors are located and named", "[configuration]") {
  const Network net = sixBusRadial();
  const ScratchDir dir("cfg");
  const std::string path = dir.write("bad.json",
                                     "{\"control\": [\n"
                                     "  {\"bus\": \"3\", \"law\": \"all_incident\", \"epsilon\": 0.1},\n"   // line 2: no C
                                     "  {\"bus\": \"4\", \"law\": \"single_line\", \"line\": \"3-4\", \"gama_max\": 5, \"epsilon\": 0.2},\n"  // line 3
                                     "  {\"bus\": \"1\", \"law\": \"single_line\", \"line\": \"1-3\", \"gamma_max\": 5, \"epsilon\": 1.5, \"C\": 1}\n"  // line 4
                                     "]}\n");
  const std::vector<Diagnostic> problems = problemsOf(readConfigurationFile(path, net));
  INFO(formatted(problems));
  CHECK(anyProblem(problems, "missing required key 'C'", 2));
  CHECK(anyProblem(problems, "unknown key 'gama_max'", 3));
  CHECK(anyProblem(problems, "gamma_max", 3));  // the suggestion / the missing key
  CHECK(anyProblem(problems, "epsilon", 4));
  CHECK(anyProblem(problems, "'C'", 4));          // C is not a single_line key
  for (const Diagnostic& d : problems) {
    CHECK(d.file == path);
    CHECK(d.column > 0);
  }
}

TEST_CASE("Configuration file: references are resolved against the network, located", "[configuration]") {
  const Network net = gridTied3();
  const ScratchDir dir("cfg");
  const std::string path = dir.write("refs.json",
                                     "{\"control\": [\n"
                                     "  {\"bus\": \"9\", \"law\": \"droop\"},\n"                                                              // 2
                                     "  {\"bus\": \"3\", \"law\": \"all_incident\", \"epsilon\": 0.1, \"C\": 0.1},\n"                         // 3
                                     "  {\"bus\": \"1\", \"law\": \"single_line\", \"line\": \"2-4\", \"gamma_max\": 5.5, \"epsilon\": 0.2},\n"  // 4
                                     "  {\"bus\": \"2\", \"law\": \"single_line\", \"line\": \"2-4\", \"gamma_max\": 5.5, \"epsilon\": 0.2},\n"  // 5
                                     "  {\"bus\": \"2\", \"law\": \"droop\"}\n"                                                               // 6
                                     "]}\n");
  const std::vector<Diagnostic> problems = problemsOf(readConfigurationFile(path, net));
  INFO(formatted(problems));
  CHECK(anyProblem(problems, "unknown bus", 2));
  CHECK(anyProblem(problems, "network bus", 3));
  CHECK(anyProblem(problems, "not incident to bus 1", 4));
  CHECK(anyProblem(problems, "listed twice", 6));
  CHECK(problems.size() == 4);
}

TEST_CASE("Configuration file: the older forms still load (design report ced, run report configuration)", "[configuration]") {
  const Network net = gridTied3();
  const ScratchDir dir("cfg");
  const std::string design = dir.write("design.json", R"({"command": "design", "valid": true,
    "ced": [{"bus": "2", "line": "2-4", "placement": "asymmetric", "gamma_max": 5.9714, "epsilon": 0.2}]})");
  const std::string run = dir.write("run.json", R"({"command": "run", "configuration":
    [{"bus": "2", "line": "2-4", "gamma_max": 5.9714, "epsilon": 0.15, "epsilon_reason": "x"}]})");
  for (const auto& [path, epsilon] : {std::pair{design, 0.2}, std::pair{run, 0.15}}) {
    const ConfigurationLoad load = readConfigurationFile(path, net);
    REQUIRE(load.ok());
    const ControlConfiguration& c = std::get<ControlConfiguration>(load.value);
    REQUIRE(c.ced.size() == 1);
    CHECK(c.ced[0].law == CedLaw::SingleLine);
    CHECK(net.line(c.ced[0].line).id == "2-4");
    CHECK(c.ced[0].gamma_max == 5.9714);
    CHECK(c.ced[0].epsilon == epsilon);
  }
  // A design report that is not valid is refused, as before.
  const std::string invalid = dir.write("invalid.json", R"({"command": "design", "valid": false, "ced": []})");
  CHECK_FALSE(readConfigurationFile(invalid, net).ok());
}

TEST_CASE("Configuration file: what controlJson writes (design -o's control) reads back the same", "[configuration]") {
  const Network net = sixBusRadial();
  ControlConfiguration control;
  control.ced.push_back({*net.findBus("3"), *net.findLine("3-4"), 9.9, 0.15});
  const BusIndex b4 = *net.findBus("4");
  control.ced.push_back({b4, net.incident(b4).front().line, 1.0, 0.1, CedLaw::AllIncident, 0.25});
  const ScratchDir dir("cfg");
  nlohmann::ordered_json doc;
  doc["control"] = controlJson(net, control);
  const ConfigurationLoad load = readConfigurationFile(dir.write("round.json", doc.dump(2)), net);
  REQUIRE(load.ok());
  const ControlConfiguration& back = std::get<ControlConfiguration>(load.value);
  REQUIRE(back.ced.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(back.ced[i].bus == control.ced[i].bus);
    CHECK(back.ced[i].law == control.ced[i].law);
    CHECK(back.ced[i].epsilon == control.ced[i].epsilon);
  }
  CHECK(back.ced[0].line == control.ced[0].line);
  CHECK(back.ced[0].gamma_max == 9.9);
  CHECK(back.ced[1].barrier_c == 0.25);
}

TEST_CASE("Configuration file: a duplicate key is an error, located (JSON parsers keep the last silently)", "[configuration]") {
  const Network net = sixBusRadial();
  const ScratchDir dir("cfg");
  const std::string path = dir.write("dup.json",
                                     "{\"control\": [\n"
                                     "  {\"bus\": \"3\", \"law\": \"all_incident\", \"epsilon\": 0.1, \"C\": 0.1, \"C\": 5}\n"
                                     "]}\n");
  const std::vector<Diagnostic> problems = problemsOf(readConfigurationFile(path, net));
  INFO(formatted(problems));
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].line == 2);
  CHECK(problems[0].what.find("duplicate") != std::string::npos);
}
