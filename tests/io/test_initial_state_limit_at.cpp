// The loader and the writer on `initial.state` and a line's `limit_at` (docs/file-format.md).
#include <catch2/catch.hpp>
#include <string>

#include "cedplan/io/network_loader.hpp"
#include "cedplan/io/network_yaml_writer.hpp"

using namespace cedplan;

namespace {

const char* const kFile = R"(cedplan: 1
name: given start
buses:
  - {id: a, kind: inverter, R: 0.5, D_load: 0.01, pg_min: -1, pg_max: 1, pl_max: 1}
  - {id: b, kind: network, D_load: 0.1, pl_max: 1}
  - {id: g, kind: infinite}
lines:
  - {from: a, to: b, B: 2.0, G: 0.2, pmax: 1.5, limit_at: to}
  - {from: b, to: g, B: 2.0, pmax: 1.5}
scenarios:
  - name: s
    duration: 5
    initial:
      pload: {b: 0.5}
      state:
        angles: {a: 0.4, b: 0.1}
        frequencies: {a: 0.0}
)";

Network loaded(const std::string& text) {
  LoadResult r = parseNetwork(text, "given.yaml");
  if (!r.ok())
    for (const Diagnostic& d : std::get<std::vector<Diagnostic>>(r.value)) UNSCOPED_INFO(d.format());
  REQUIRE(r.ok());
  return std::get<Network>(std::move(r.value));
}

}  // namespace

TEST_CASE("initial.state and limit_at load, the infinite bus may be left out of the angles", "[io][initial_state]") {
  const Network net = loaded(kFile);
  CHECK(net.lines()[0].limit_at == LimitAt::To);
  CHECK(net.lines()[1].limit_at == LimitAt::Both);  // the default
  const Scenario& s = net.scenarios()[0];
  REQUIRE(s.state);
  REQUIRE(s.state->angles.size() == 2);
  CHECK(net.bus(s.state->angles[0].first).id == "a");
  CHECK(s.state->angles[0].second == 0.4);
  CHECK(s.state->angles[1].second == 0.1);
  REQUIRE(s.state->frequencies.size() == 1);
  CHECK(s.state->frequencies[0].second == 0.0);
  const std::vector<double> angles = givenAngles(s, net.numBuses(), net.infiniteBus());
  CHECK(angles == std::vector<double>{0.4, 0.1, 0.0});
}

TEST_CASE("the writer keeps initial.state and limit_at: written and read back, the same", "[io][initial_state]") {
  const Network net = loaded(kFile);
  const Network again = loaded(io::writeNetworkYaml(net));
  CHECK(again.lines()[0].limit_at == LimitAt::To);
  REQUIRE(again.scenarios()[0].state);
  CHECK(again.scenarios()[0].state->angles == net.scenarios()[0].state->angles);
  CHECK(again.scenarios()[0].state->frequencies == net.scenarios()[0].state->frequencies);
}
