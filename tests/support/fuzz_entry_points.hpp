#pragma once
// One input through each fuzzed entry point (fuzz/, docs/reliability.md "Fuzzing"). The
// libFuzzer targets and the replay test tests/*/test_fuzz_regressions.cpp call the same
// functions, so a regression file exercises exactly what the fuzzer ran.
//
// Each function returns how the input was handled. A crash, a hang, an exception other than
// the documented I/O-boundary errors, or a broken invariant (thrown as InvariantViolation) is
// a finding.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cedplan::fuzzing {

enum class Outcome {
  Accepted,        // the input was valid and fully processed
  Rejected,        // the input was refused with located diagnostics (exit 2 in the CLI)
  Skipped,         // valid, but larger than the target's work bound (design only)
  NumericalError,  // valid input, a result was NaN: a named NumericalError (exit 3 in the CLI)
};

[[nodiscard]] const char* toString(Outcome outcome);

// A property every input must keep (e.g. "an imported file loads"); a finding when broken.
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Work bound of the design target: larger networks are skipped, searches stop after this long.
inline constexpr std::size_t kDesignMaxBuses = 12;
inline constexpr std::size_t kDesignMaxLines = 18;
inline constexpr double kDesignSearchTimeLimitS = 1.0;

// `cedplan validate`: YAML parse, schema, semantic checks (parseNetwork).
[[nodiscard]] Outcome validateNetworkText(std::string_view bytes);

// `cedplan import matpower`: importMatpower with the default options; an import that succeeds
// must produce a file that parseNetwork accepts.
[[nodiscard]] Outcome importMatpowerText(std::string_view bytes);

// A small network file decoded from arbitrary bytes: bus kinds, ranges, a spanning tree plus
// chords, susceptances and ratings, each drawn from the next byte within the valid ranges of
// SPEC §10 (so that most inputs validate and reach design).
[[nodiscard]] std::string decodeNetworkYaml(std::string_view bytes);

// `cedplan design` with default options (search bounded by kDesignSearchTimeLimitS) on the
// bytes as a network file if they validate, else on decodeNetworkYaml(bytes); networks above
// kDesignMaxBuses / kDesignMaxLines are skipped.
[[nodiscard]] Outcome designNetworkInput(std::string_view bytes);

}  // namespace cedplan::fuzzing
