// Every examples/*.yaml loads and equals the network built in code (tests/support).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cedplan/io/network_loader.hpp"
#include "support/example_networks.hpp"

namespace {

using cedplan::Network;

constexpr double kParseTolerance = 1e-15;  // decimal text vs. values computed in code (pi/10)

void requireSameValue(double loaded, double built) {
  if (std::isinf(built)) {
    REQUIRE(loaded == built);
  } else {
    REQUIRE(loaded == Approx(built).epsilon(kParseTolerance).margin(kParseTolerance));
  }
}

using Injection = std::vector<std::pair<cedplan::BusIndex, double>>;

void requireSameInjections(Injection loaded, Injection built) {
  const auto by_bus = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::sort(loaded.begin(), loaded.end(), by_bus);
  std::sort(built.begin(), built.end(), by_bus);
  REQUIRE(loaded.size() == built.size());
  for (std::size_t i = 0; i < loaded.size(); ++i) {
    REQUIRE(loaded[i].first == built[i].first);
    requireSameValue(loaded[i].second, built[i].second);
  }
}

void requireSameNetwork(const Network& loaded, const Network& built) {
  CHECK(loaded.name().starts_with(built.name()));
  REQUIRE(loaded.numBuses() == built.numBuses());
  for (std::size_t b = 0; b < built.numBuses(); ++b) {
    const cedplan::Bus& l = loaded.buses()[b];
    const cedplan::Bus& e = built.buses()[b];
    INFO("bus " << e.id);
    REQUIRE(l.id == e.id);
    REQUIRE(l.kind == e.kind);
    requireSameValue(l.voltage, e.voltage);
    requireSameValue(l.droop_gain, e.droop_gain);
    requireSameValue(l.load_damping, e.load_damping);
    requireSameValue(l.pg_min, e.pg_min);
    requireSameValue(l.pg_max, e.pg_max);
    requireSameValue(l.pl_max, e.pl_max);
  }
  REQUIRE(loaded.numLines() == built.numLines());
  for (std::size_t k = 0; k < built.numLines(); ++k) {
    const cedplan::Line& l = loaded.lines()[k];
    const cedplan::Line& e = built.lines()[k];
    INFO("line " << e.id);
    REQUIRE(l.id == e.id);
    REQUIRE(l.from == e.from);
    REQUIRE(l.to == e.to);
    requireSameValue(l.susceptance, e.susceptance);
    requireSameValue(l.pmax, e.pmax);
    requireSameValue(l.conductance, e.conductance);
  }
  REQUIRE(loaded.scenarios().size() == built.scenarios().size());
  for (std::size_t s = 0; s < built.scenarios().size(); ++s) {
    const cedplan::Scenario& l = loaded.scenarios()[s];
    const cedplan::Scenario& e = built.scenarios()[s];
    INFO("scenario " << e.name);
    REQUIRE(l.name == e.name);
    requireSameValue(l.duration, e.duration);
    requireSameInjections(l.initial.pref, e.initial.pref);
    requireSameInjections(l.initial.pload, e.initial.pload);
    REQUIRE(l.steps.size() == e.steps.size());
    for (std::size_t k = 0; k < e.steps.size(); ++k) {
      requireSameValue(l.steps[k].at, e.steps[k].at);
      requireSameInjections(l.steps[k].change.pref, e.steps[k].change.pref);
      requireSameInjections(l.steps[k].change.pload, e.steps[k].change.pload);
    }
  }
}

Network loadExample(const std::string& file) {
  return cedplan::loadNetwork(std::filesystem::path(CEDPLAN_SOURCE_DIR) / "examples" / file);
}

}  // namespace

TEST_CASE("examples/six_bus_radial.yaml equals the in-code network", "[io][examples]") {
  requireSameNetwork(loadExample("six_bus_radial.yaml"), cedplan::testing::sixBusRadial());
}

TEST_CASE("examples/grid_tied3.yaml equals the in-code network", "[io][examples]") {
  requireSameNetwork(loadExample("grid_tied3.yaml"), cedplan::testing::gridTied3());
}

TEST_CASE("examples/star6.yaml equals the in-code network", "[io][examples]") {
  requireSameNetwork(loadExample("star6.yaml"), cedplan::testing::star6());
}

TEST_CASE("examples/six_bus_meshed.yaml equals the in-code network", "[io][examples]") {
  requireSameNetwork(loadExample("six_bus_meshed.yaml"), cedplan::testing::sixBusMeshed());
}

TEST_CASE("every file in examples/ loads without diagnostics", "[io][examples]") {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(CEDPLAN_SOURCE_DIR) / "examples")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const cedplan::LoadResult result = cedplan::readNetworkFile(entry.path());
    INFO(entry.path().string());
    if (!result.ok())
      for (const auto& d : std::get<std::vector<cedplan::Diagnostic>>(result.value)) UNSCOPED_INFO(d.format());
    CHECK(result.ok());
  }
  CHECK(count >= 4);
}

TEST_CASE("the schema is embedded: loading works from another working directory", "[io][examples]") {
  const std::filesystem::path example = std::filesystem::path(CEDPLAN_SOURCE_DIR) / "examples" / "star6.yaml";
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(std::filesystem::temp_directory_path());
  const cedplan::LoadResult result = cedplan::readNetworkFile(example);
  std::filesystem::current_path(before);
  CHECK(result.ok());
}
