// The YAML writer: write then parse gives the same network (examples, odd ids, imports).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>

#include "cedplan/io/network_yaml_writer.hpp"  // private header of the io module
#include "cedplan/io/importers.hpp"
#include "cedplan/io/network_loader.hpp"
#include "support/example_networks.hpp"
#include "support/json_schema.hpp"

namespace {

using cedplan::Network;

void requireSameChange(const Network& a, const cedplan::InputChange& x, const Network& b,
                       const cedplan::InputChange& y) {
  REQUIRE(x.pref.size() == y.pref.size());
  REQUIRE(x.pload.size() == y.pload.size());
  for (std::size_t i = 0; i < x.pref.size(); ++i) {
    CHECK(a.bus(x.pref[i].first).id == b.bus(y.pref[i].first).id);
    CHECK(x.pref[i].second == y.pref[i].second);
  }
  for (std::size_t i = 0; i < x.pload.size(); ++i) {
    CHECK(a.bus(x.pload[i].first).id == b.bus(y.pload[i].first).id);
    CHECK(x.pload[i].second == y.pload[i].second);
  }
}

// Exact equality: the writer's numbers must read back bit for bit.
void requireSame(const Network& a, const Network& b) {
  CHECK(a.name() == b.name());
  REQUIRE(a.numBuses() == b.numBuses());
  for (std::size_t i = 0; i < a.numBuses(); ++i) {
    const cedplan::Bus& x = a.buses()[i];
    const cedplan::Bus& y = b.buses()[i];
    INFO("bus " << x.id);
    CHECK(x.id == y.id);
    CHECK(x.kind == y.kind);
    CHECK(x.voltage == y.voltage);
    CHECK(x.droop_gain == y.droop_gain);
    CHECK(x.load_damping == y.load_damping);
    CHECK(x.pg_min == y.pg_min);
    CHECK(x.pg_max == y.pg_max);
    CHECK(x.pl_max == y.pl_max);
  }
  REQUIRE(a.numLines() == b.numLines());
  for (std::size_t i = 0; i < a.numLines(); ++i) {
    const cedplan::Line& x = a.lines()[i];
    const cedplan::Line& y = b.lines()[i];
    INFO("line " << x.id);
    CHECK(x.id == y.id);
    CHECK(x.from == y.from);
    CHECK(x.to == y.to);
    CHECK(x.susceptance == y.susceptance);
    CHECK(x.pmax == y.pmax);
    CHECK(x.conductance == y.conductance);
  }
  REQUIRE(a.scenarios().size() == b.scenarios().size());
  for (std::size_t s = 0; s < a.scenarios().size(); ++s) {
    const cedplan::Scenario& x = a.scenarios()[s];
    const cedplan::Scenario& y = b.scenarios()[s];
    CHECK(x.name == y.name);
    CHECK(x.duration == y.duration);
    requireSameChange(a, x.initial, b, y.initial);
    REQUIRE(x.steps.size() == y.steps.size());
    for (std::size_t k = 0; k < x.steps.size(); ++k) {
      CHECK(x.steps[k].at == y.steps[k].at);
      requireSameChange(a, x.steps[k].change, b, y.steps[k].change);
    }
  }
}

Network parsed(const std::string& yaml) {
  const cedplan::LoadResult r = cedplan::parseNetwork(yaml, "written.yaml");
  if (!r.ok()) {
    for (const auto& d : std::get<std::vector<cedplan::Diagnostic>>(r.value)) UNSCOPED_INFO(d.format());
  }
  INFO(yaml);
  REQUIRE(r.ok());
  return std::get<Network>(r.value);
}

}  // namespace

TEST_CASE("writing every example and parsing it back gives the same network", "[writer]") {
  std::size_t examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cedplan::testing::sourcePath("examples"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++examples;
    INFO(entry.path().string());
    const cedplan::LoadResult r = cedplan::readNetworkFile(entry.path());
    REQUIRE(r.ok());
    const Network& original = std::get<Network>(r.value);
    requireSame(original, parsed(cedplan::io::writeNetworkYaml(original)));
  }
  CHECK(examples >= 4);
}

TEST_CASE("odd ids, voltages, conductances and comments round-trip", "[writer]") {
  using cedplan::Bus;
  using cedplan::BusIndex;
  using cedplan::BusKind;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Bus> buses{
      {"01", BusKind::Inverter, 1.05, 0.1, 0.0, -1.0, 2.5, 0.3},
      {"a \"quoted\" \\ id: #x", BusKind::Network, 0.98, 0.0, 0.02, 0.1, 0.1, 1.0 / 3.0},
      {"12345678901234", BusKind::Infinite, 1.0, 0.0, 0.0, -inf, inf, 0.0},
      {"7", BusKind::Network, 1.0, 0.0, 1e-7, 0.0, 0.0, 2.0},
  };
  std::vector<cedplan::Line> lines{
      {"01-a \"quoted\" \\ id: #x", BusIndex{0}, BusIndex{1}, 10.0, 3.0, 0.0},
      {"tie", BusIndex{1}, BusIndex{2}, 0.1 + 0.2, 0.1, 0.5},
      {"42", BusIndex{2}, BusIndex{3}, 1e-3, 9e-4, 0.0},
  };
  // The constant source at the quoted bus named at its 0.1 p.u. (unnamed, P_Ref = 0 lies outside
  // its range [0.1, 0.1]).
  cedplan::Scenario scenario{
      "step \"one\"", 5.0, {{{BusIndex{0}, 0.5}, {BusIndex{1}, 0.1}}, {{BusIndex{3}, 1.25}}}, {}};
  scenario.steps.push_back({1.0, {{}, {{BusIndex{1}, 0.25}}}});
  scenario.steps.push_back({2.0, {}});
  const Network network("name with \"quotes\" and Δω", buses, lines, {scenario});
  cedplan::io::NetworkYamlAnnotations notes;
  notes.header = {"first line", "", "second\nline # with hash"};
  notes.bus_comments = {"", "comment\nwith newline"};
  notes.line_comments = {"x"};
  const std::string yaml = cedplan::io::writeNetworkYaml(network, notes);
  CHECK(yaml.starts_with("# first line\n#\n# second line # with hash\ncedplan: 1\n"));
  requireSame(network, parsed(yaml));
}

TEST_CASE("a name holding control characters or a bidi override is written escaped, and refused on reading",
          "[writer][terminal]") {
  // Issue 15 item 6: an importer's names come from files the user did not write.
  const cedplan::Network ok = cedplan::testing::sixBusRadial();
  const cedplan::Network hostile(std::string("evil\x1b[2J\n") + "\xE2\x80\xAE" + "txt", ok.buses(), ok.lines(), {});
  const std::string yaml = cedplan::io::writeNetworkYaml(hostile);
  CHECK(yaml.find("name: \"evil\\u001b[2J\\u000a\\u202etxt\"\n") != std::string::npos);
  CHECK(yaml.find('\x1b') == std::string::npos);
  CHECK(yaml.find("\xE2\x80\xAE") == std::string::npos);
  const cedplan::LoadResult r = cedplan::parseNetwork(yaml, "written.yaml");
  REQUIRE_FALSE(r.ok());
  CHECK(std::get<std::vector<cedplan::Diagnostic>>(r.value).front().what == "control character U+001B in a string");
}

TEST_CASE("an imported case round-trips through the writer", "[writer]") {
  const std::filesystem::path file = cedplan::testing::sourcePath("../shared/cases/matpower/case118.m");
  REQUIRE(std::filesystem::exists(file));
  const cedplan::ImportResult r = cedplan::importMatpowerFile(file, {});
  REQUIRE(r.ok());
  const Network once = parsed(r.yaml);
  requireSame(once, parsed(cedplan::io::writeNetworkYaml(once)));
}
