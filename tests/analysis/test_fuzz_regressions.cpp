// tests/data/fuzz/design: networks replayed through the design fuzz target's entry point
// (validate, then design with a bounded search; docs/reliability.md "Fuzzing").
#include <catch2/catch.hpp>

#include "support/fuzz_entry_points.hpp"
#include "support/fuzz_replay.hpp"

TEST_CASE("fuzz regressions: design on fuzzed networks ends with a result or a named error", "[analysis][fuzz]") {
  cedplan::testing::replayFuzzRegressions("design", &cedplan::fuzzing::designNetworkInput);
}
