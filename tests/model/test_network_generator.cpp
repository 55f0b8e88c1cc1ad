#include <catch2/catch.hpp>

#include "cedplan/model/network_generator.hpp"
#include "cedplan/model/validation.hpp"

using namespace cedplan;

TEST_CASE("generated networks are valid, connected, of the asked size and deterministic", "[model][generator]") {
  for (const std::size_t extra : {0, 3, 12}) {
    for (const bool grid : {false, true}) {
      NetworkGeneratorOptions options;
      options.buses = 30;
      options.extra_lines = extra;
      options.infinite_bus = grid;
      REQUIRE(generatorOptionProblems(options).empty());
      for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const Network net = generateNetwork(options, seed);
        INFO("extra " << extra << " seed " << seed);
        CHECK(net.numBuses() == 30);
        CHECK(net.numLines() == 29 + extra);
        CHECK(checkNetwork(net).empty());  // includes connectivity and 0 < pmax < C
        CHECK(net.isRadial() == (extra == 0));
        CHECK(net.infiniteBus().has_value() == grid);
        const Network again = generateNetwork(options, seed);
        for (std::size_t l = 0; l < net.numLines(); ++l) {
          CHECK(net.line(LineIndex{l}).id == again.line(LineIndex{l}).id);
          CHECK(net.line(LineIndex{l}).pmax == again.line(LineIndex{l}).pmax);
        }
      }
    }
  }
}

TEST_CASE("generator options are checked", "[model][generator]") {
  NetworkGeneratorOptions options;
  options.buses = 4;
  options.extra_lines = 4;  // K4 has 6 edges: 3 beyond a spanning tree
  CHECK(generatorOptionProblems(options).size() == 1);
  options.extra_lines = 3;
  CHECK(generatorOptionProblems(options).empty());
  options.pmax_fraction_max = 1.0;
  CHECK_FALSE(generatorOptionProblems(options).empty());
}
