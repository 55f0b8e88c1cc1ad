// tests/data/fuzz/{network_yaml,matpower}: inputs the fuzzers found or started from, replayed
// through the fuzz targets' entry points (docs/reliability.md "Fuzzing").
#include <catch2/catch.hpp>

#include "support/fuzz_entry_points.hpp"
#include "support/fuzz_replay.hpp"

TEST_CASE("fuzz regressions: network YAML inputs validate or fail with diagnostics", "[io][fuzz]") {
  cedplan::testing::replayFuzzRegressions("network_yaml", &cedplan::fuzzing::validateNetworkText);
}

TEST_CASE("fuzz regressions: MATPOWER inputs import to a loadable file or fail with diagnostics", "[io][fuzz]") {
  cedplan::testing::replayFuzzRegressions("matpower", &cedplan::fuzzing::importMatpowerText);
}
