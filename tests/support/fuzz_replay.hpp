#pragma once
// Replay of tests/data/fuzz/<target>/: every file goes through the fuzz target's entry point
// (fuzz_entry_points.hpp) and must end with the outcome its manifest.tsv states, within the
// fuzzer's per-input timeout.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "support/fuzz_entry_points.hpp"

namespace cedplan::testing {

// The fuzzer's -timeout (scripts/fuzz.sh): a replayed input must finish well within it.
inline constexpr double kFuzzReplayTimeLimitS = 10.0;

struct FuzzRegression {
  std::filesystem::path file;
  fuzzing::Outcome expected = fuzzing::Outcome::Rejected;
  std::string note;  // what the input found or exercises
};

// Rows of tests/data/fuzz/<target>/manifest.tsv: file, outcome (accepted|rejected|skipped|
// numerical error), note. Every other file of the folder must be listed (else the test fails).
[[nodiscard]] std::vector<FuzzRegression> fuzzRegressions(std::string_view target);

// Run every regression of `target` through `entry` and check outcome, exception and time.
void replayFuzzRegressions(std::string_view target, fuzzing::Outcome (*entry)(std::string_view));

}  // namespace cedplan::testing
