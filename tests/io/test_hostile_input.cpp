// Hostile input (issue 5, item 3): every document is generated here, not stored. Each case must
// end in one clear, located diagnostic (exit 2 from the CLI), never a crash, hang or exhaustion.
// No test here is timed; the scaling figures are in docs/reliability.md (bench/scale-input.sh).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cedplan/io/input_limits.hpp"
#include "cedplan/io/network_loader.hpp"
#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::ScratchDir;

namespace {

using cedplan::Diagnostic;
using cedplan::InputLimits;
using cedplan::testing::runCli;
using cedplan::testing::sourcePath;

// Three buses in a chain and one scenario. Line numbers: 4-6 buses, 8-9 lines, 12 duration,
// 13 the scenario's initial inputs.
const std::string kBase = R"(cedplan: 1
name: hostile base
buses:
  - {id: 1, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 1.0}
  - {id: 2, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1.0, pg_max: 1.0, pl_max: 1.0}
  - {id: 3, kind: network, D_load: 0.01, pl_max: 0.5}
lines:
  - {from: 1, to: 2, B: 2.0, pmax: 1.5}
  - {from: 2, to: 3, B: 2.0, pmax: 1.5}
scenarios:
  - name: s
    duration: 10.0
    initial: {pref: {1: 0.5}, pload: {3: 0.25}}
)";

// kBase with the first occurrence of `from` (which must exist) replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  const std::size_t at = kBase.find(from);
  REQUIRE(at != std::string::npos);
  std::string text = kBase;
  text.replace(at, from.size(), to);
  return text;
}

std::vector<Diagnostic> problemsOf(const std::string& text, const InputLimits& limits = {}) {
  const cedplan::LoadResult result = cedplan::parseNetwork(text, "hostile.yaml", limits);
  REQUIRE_FALSE(result.ok());
  const auto& diagnostics = std::get<std::vector<Diagnostic>>(result.value);
  REQUIRE_FALSE(diagnostics.empty());
  return diagnostics;
}

// The diagnostic whose formatted text contains `text` (the test fails when there is none).
Diagnostic findProblem(const std::vector<Diagnostic>& diagnostics, const std::string& text) {
  for (const Diagnostic& d : diagnostics)
    if (d.format().find(text) != std::string::npos) return d;
  for (const Diagnostic& d : diagnostics) UNSCOPED_INFO(d.format());
  FAIL("no diagnostic contains: " << text);
  return {};
}

// `cedplan validate` on `text`: exit 2 and `message` on stderr; returns stderr.
std::string validateRefuses(const std::string& text, const std::string& message,
                            const std::vector<std::string>& global_options = {}) {
  const ScratchDir dir{"hostile"};
  const std::string file = dir.write("net.yaml", text);
  std::vector<std::string> args = global_options;
  args.insert(args.end(), {"validate", file});
  const auto result = runCli(args);
  INFO(result.err);
  CHECK(result.exit_code == 2);
  CHECK(result.err.find(file + ":") == 0);
  CHECK(result.err.find(message) != std::string::npos);
  return result.err;
}

// Radial chain of `buses` passive buses fed by one inverter: the "trivial YAML" of item 3.
std::string chainNetwork(std::size_t buses) {
  std::string text = "cedplan: 1\nname: chain\nbuses:\n";
  text.reserve(buses * 80);
  text += "  - {id: 1, kind: inverter, R: 0.3, D_load: 0.001, pg_min: -1, pg_max: 1, pl_max: 1}\n";
  for (std::size_t b = 2; b <= buses; ++b) text += "  - {id: " + std::to_string(b) + ", kind: network, D_load: 0.01, pl_max: 0}\n";
  text += "lines:\n";
  for (std::size_t b = 2; b <= buses; ++b)
    text += "  - {from: " + std::to_string(b - 1) + ", to: " + std::to_string(b) + ", B: 2, pmax: 1}\n";
  return text;
}

}  // namespace

TEST_CASE("hostile: the base document is valid (every case below breaks one thing)", "[io][hostile]") {
  const cedplan::LoadResult result = cedplan::parseNetwork(kBase, "hostile.yaml");
  REQUIRE(result.ok());
  CHECK(std::get<cedplan::Network>(result.value).numBuses() == 3);
  const ScratchDir dir{"hostile"};
  const auto cli = runCli({"validate", dir.write("base.yaml", kBase)});
  CHECK(cli.exit_code == 0);
  CHECK(cli.out.find("ok (3 buses, 2 lines, 1 scenarios)") != std::string::npos);
}

TEST_CASE("hostile: 1e5 levels of nesting stop at level 65 with a located error", "[io][hostile]") {
  constexpr std::size_t kDepth = 100'000;
  SECTION("flow sequences, unclosed") {
    // "name: [[[[..." : the root mapping is level 1, so the 64th '[' (column 70) is level 65.
    // yaml-cpp marks unclosed flow collections early (column 39 with yaml-cpp 0.7): the
    // position is on the run of brackets, not necessarily on the 64th.
    const std::string text = "cedplan: 1\nname: " + std::string(kDepth, '[') + "\n";
    const Diagnostic d = findProblem(problemsOf(text), "nesting too deep");
    CHECK(d.line == 2);
    CHECK(d.column > 6);
    CHECK(d.column <= 6 + 64);
    CHECK(d.expected == "at most 64 levels of lists and mappings");
    validateRefuses(text, ":2:" + std::to_string(d.column) + ": error: nesting too deep");
  }
  SECTION("flow mappings, closed") {
    std::string text = "cedplan: 1\nname: ";
    for (std::size_t i = 0; i < kDepth; ++i) text += "{a: ";
    text += "1" + std::string(kDepth, '}') + "\n";
    const Diagnostic d = findProblem(problemsOf(text), "nesting too deep");
    CHECK(d.line == 2);
    CHECK(d.column == 6 + 4 * 63 + 1);  // the 64th "{a: " opens level 65
    validateRefuses(text, "nesting too deep");
  }
  SECTION("block sequences") {
    std::string text = "cedplan: 1\nname:\n";
    for (std::size_t i = 0; i < 2'000; ++i) text += std::string(2 * i, ' ') + "-\n";
    const Diagnostic d = findProblem(problemsOf(text), "nesting too deep");
    CHECK(d.line == 3 + 63);
    validateRefuses(text, "nesting too deep");
  }
}

TEST_CASE("hostile: billion laughs is refused at the node budget without being expanded", "[io][hostile]") {
  // Nine levels of ten aliases: 10^9 leaves if expanded.
  std::string text = "cedplan: 1\nname: laughs\nbuses:\n  - {id: 1, kind: infinite}\nx0: &l0 [lol]\n";
  for (int level = 1; level <= 9; ++level) {
    text += "x" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *l" : "*l") + std::to_string(level - 1);
    text += "]\n";
  }
  const InputLimits limits;
  const std::size_t budget = 1'000'000 + 17 * limits.max_buses + 13 * limits.max_lines;
  const Diagnostic d = findProblem(problemsOf(text), "document too large after alias expansion");
  CHECK(d.expected == "at most " + std::to_string(budget) + " YAML nodes with aliases expanded (nested aliases multiply)");
  // Level 7 holds 10^7 leaves: the first of its aliases that crosses the budget.
  CHECK(d.line == 5 + 7);
  validateRefuses(text, ":12:");
  validateRefuses(text, "document too large after alias expansion");
  // With lower element limits the budget shrinks with them: level 6 (10^6 + 1.1e5) already fails.
  InputLimits small;
  small.max_buses = 10;
  small.max_lines = 10;
  CHECK(findProblem(problemsOf(text, small), "after alias expansion").line == 5 + 6);
}

TEST_CASE("hostile: flat junk without aliases hits the node budget with its own message", "[io][hostile]") {
  InputLimits limits;
  limits.max_buses = 1;
  limits.max_lines = 1;  // budget 1e6 + 30 nodes
  std::string text = "cedplan: 1\nname: [";
  for (std::size_t i = 0; i < 1'000'100; ++i) text += "0,";
  text += "0]\n";
  const Diagnostic d = findProblem(problemsOf(text, limits), "document too large");
  CHECK(d.what == "document too large");
  CHECK(d.expected.find("at most 1000030 YAML nodes (1e6 plus 17 per bus and 13 per line allowed by --max-buses and "
                        "--max-lines)") == 0);
  validateRefuses(text, "error: document too large (key 'name[", {"--max-buses", "1", "--max-lines", "1"});
}

TEST_CASE("hostile: files above the size limit are refused naming the limit and its option", "[io][hostile]") {
  const ScratchDir dir{"hostile"};
  SECTION("default 64 MiB: a sparse file of 64 MiB + 1 byte is refused before it is read") {
    const std::filesystem::path file = dir.path() / "huge.yaml";
    { std::ofstream touch(file); }
    std::filesystem::resize_file(file, (std::uintmax_t{64} << 20) + 1);
    const auto result = runCli({"validate", file.string()});
    CHECK(result.exit_code == 2);
    CHECK(result.err == file.string() +
                            ":0:0: error: file too large (67108865 bytes) (key ''): at most 67108864 bytes (the "
                            "input size limit; raise it with --max-input-size)\n");
    // Raised with the option, the same file is read and fails on its content (64 MiB of NULs).
    const auto raised = runCli({"--max-input-size", "65M", "validate", file.string()});
    CHECK(raised.exit_code == 2);
    CHECK(raised.err.find(":1:1: error: binary data (control byte 0x00)") != std::string::npos);
  }
  SECTION("a lowered limit, in bytes or with a unit, before or after the subcommand") {
    const std::string file = dir.write("net.yaml", kBase);  // 450 bytes
    const std::size_t size = std::filesystem::file_size(file);
    REQUIRE(size > 256);
    REQUIRE(size < 1024);
    const auto low = runCli({"--max-input-size", "256", "validate", file});
    CHECK(low.exit_code == 2);
    CHECK(low.err.find("file too large (" + std::to_string(size) + " bytes)") != std::string::npos);
    CHECK(low.err.find("at most 256 bytes (the input size limit; raise it with --max-input-size)") != std::string::npos);
    CHECK(runCli({"--max-input-size", "1K", "validate", file}).exit_code == 0);
    CHECK(runCli({"validate", "--max-input-size", "1KiB", file}).exit_code == 0);
    CHECK(runCli({"bounds", file, "--max-input-size", "100"}).exit_code == 2);
    // The library limit alone, on text.
    InputLimits limits;
    limits.max_bytes = 100;
    CHECK(findProblem(problemsOf(kBase, limits), "file too large").expected.find("at most 100 bytes") == 0);
  }
  SECTION("a device is read only up to the limit") {
    const auto result = runCli({"--max-input-size", "1M", "validate", "/dev/zero"});
    CHECK(result.exit_code == 2);
    CHECK(result.err.find("/dev/zero:0:0: error: file too large (more than 1048576 bytes)") == 0);
  }
  SECTION("malformed sizes are usage errors") {
    for (const std::string bad : {"0", "-5", "12X", "", "1.5M", "99999999999999999999G"}) {
      const auto result = runCli({"--max-input-size", bad, "validate", sourcePath("examples/star6.yaml")});
      INFO(bad << ": " << result.err);
      CHECK(result.exit_code == 2);
      CHECK(result.err.find("--max-input-size") != std::string::npos);
    }
  }
}

TEST_CASE("hostile: numbers out of range are located errors", "[io][hostile]") {
  struct Case {
    std::string from, to;
    int line;
    std::string message;
  };
  const std::vector<Case> cases{
      {"B: 2.0, pmax: 1.5", "B: 1e400, pmax: 1.5", 8, "value 1e400 is not a finite number"},
      {"pl_max: 0.5", "pl_max: -1e400", 6, "value -1e400 is not a finite number"},
      {"pmax: 1.5", "pmax: 1e-400", 8, "expected pmax > 0"},  // underflows to 0
      {"R: 0.3", "R: " + std::string(400, '9'), 4, "is not a finite number"},
      {"{id: 2,", "{id: 99999999999999999999999,", 5, "expected a string or an integer, got number 99999999999999999999999"},
      {"{id: 2,", "{id: 1e400,", 5, "value 1e400 is not a finite number"},
      {"R: 0.3", "R: 0", 4, "R = 0"},
      {"R: 0.3", "R: -0.3", 4, "R = -0.3"},
      {"B: 2.0", "B: 0", 8, "B > 0"},
      {"B: 2.0", "B: -2.0", 8, "B > 0"},
      {"pmax: 1.5", "pmax: 0", 8, "expected pmax > 0"},
      {"pmax: 1.5", "pmax: 2.0", 8, "not below its transfer capacity"},
      {"duration: 10.0", "duration: 0", 12, "expected duration > 0"},
      {"duration: 10.0", "duration: -1e300", 12, "expected duration > 0"},
      {"D_load: 0.01", "D_load: 0", 6, "D_load > 0 at a network bus"},
      {"{id: 1, kind: inverter, R: 0.3,", "{id: 1, kind: inverter, V: 0, R: 0.3,", 4, "expected V > 0"},
      {"cedplan: 1", "cedplan: 18446744073709551617", 1, "cedplan"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.to) {
      const std::string text = edited(c.from, c.to);
      const Diagnostic d = findProblem(problemsOf(text), c.message);
      CHECK(d.line == c.line);
      validateRefuses(text, ":" + std::to_string(c.line) + ":");
      validateRefuses(text, c.message);
    }
  }
}

TEST_CASE("hostile: NaN and infinities where the format forbids them", "[io][hostile]") {
  struct Case {
    std::string from, to;
    int line;
    std::string message;
  };
  const std::vector<Case> cases{
      {"pmax: 1.5", "pmax: .nan", 8, "value .nan is not a finite number"},
      {"B: 2.0", "B: .inf", 8, "value .inf is not a finite number"},
      {"R: 0.3", "R: .NaN", 4, "value .NaN is not a finite number"},
      {"pg_min: -1.0", "pg_min: -.inf", 4, "value -.inf is not a finite number"},
      {"pg_max: 1.0", "pg_max: .Inf", 4, "value .Inf is not a finite number"},
      {"pload: {3: 0.25}", "pload: {3: .nan}", 13, "value .nan is not a finite number"},
      {"duration: 10.0", "duration: .inf", 12, "value .inf is not a finite number"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.to) {
      const std::string text = edited(c.from, c.to);
      const Diagnostic d = findProblem(problemsOf(text), c.message);
      CHECK(d.line == c.line);
      validateRefuses(text, c.message);
    }
  }
  // An infinite bus is the one place where the range is unbounded, and it is implied, not written.
  const std::string grid = edited("{id: 3, kind: network, D_load: 0.01, pl_max: 0.5}", "{id: 3, kind: infinite, pg_max: .inf}");
  validateRefuses(grid, "value .inf is not a finite number");
}

TEST_CASE("hostile: duplicate keys at every level are located at the second one", "[io][hostile]") {
  struct Case {
    std::string from, to;
    int line;
    std::string message;
  };
  const std::vector<Case> cases{
      {"B: 2.0, pmax: 1.5}", "B: 2.0, pmax: 1.5, B: 3.0}", 8, "duplicate key 'B'"},
      {"name: hostile base\n", "name: hostile base\nname: again\n", 3, "duplicate key 'name'"},
      {"pref: {1: 0.5}", "pref: {1: 0.5, 1: 0.7}", 13, "duplicate key '1'"},
      {"pref: {1: 0.5}", "pref: {1: 0.5, 0x1: 0.7}", 13, "duplicate key '1'"},  // same integer
      {"    duration: 10.0\n", "    duration: 10.0\n    duration: 20.0\n", 13, "duplicate key 'duration'"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.to) {
      const std::string text = edited(c.from, c.to);
      const Diagnostic d = findProblem(problemsOf(text), c.message);
      CHECK(d.line == c.line);
      CHECK(d.expected.find("each key once per mapping (first given at line ") == 0);
      validateRefuses(text, c.message);
    }
  }
}

TEST_CASE("hostile: bytes that are not UTF-8 are located by line and column", "[io][hostile]") {
  struct Case {
    std::string bytes;
    std::string what;
  };
  const std::vector<Case> cases{
      {"\xff", "lone 0xFF"},
      {"\xc0\xaf", "overlong '/'"},
      {"\xed\xa0\x80", "UTF-16 surrogate"},
      {"\xf4\x90\x80\x80", "above U+10FFFF"},
      {"\xe2\x82", "truncated sequence"},
      {"\x80", "continuation byte alone"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.what) {
      const std::string text = edited("name: hostile base", "name: hostile" + c.bytes + " base");
      const Diagnostic d = findProblem(problemsOf(text), "invalid UTF-8 byte sequence");
      CHECK(d.line == 2);
      CHECK(d.column == 14);
      validateRefuses(text, ":2:14: error: invalid UTF-8 byte sequence");
    }
  }
  // Truncated at the very end of the file, and a UTF-16 file (byte order mark FF FE).
  CHECK(findProblem(problemsOf(kBase + "#\xe2"), "invalid UTF-8").line == 14);
  CHECK(findProblem(problemsOf(std::string("\xff\xfe") + "c"), "invalid UTF-8").line == 1);
  // Well-formed UTF-8 is fine anywhere text is allowed.
  CHECK(cedplan::parseNetwork(edited("name: hostile base", "name: Netz \xce\xb3-Pr\xc3\xbc" "fung \xf0\x9f\x94\x8c"),
                              "x")
            .ok());
}

TEST_CASE("hostile: networks above the bus or line limit are refused as they are read", "[io][hostile]") {
  SECTION("library: 1e6 buses of trivial YAML stop at bus 100001 (default --max-buses)") {
    const std::string text = chainNetwork(1'000'000);
    InputLimits limits;
    limits.max_bytes = std::size_t{1} << 30;  // the text is ~70 MB: past the size limit too
    REQUIRE(text.size() > InputLimits{}.max_bytes);
    const std::vector<Diagnostic> problems = problemsOf(text, limits);
    REQUIRE(problems.size() == 1);
    CHECK(problems[0].line == 4 + 100'000);  // bus 1 on line 4
    CHECK(problems[0].what == "too many buses (more than 100000)");
    CHECK(problems[0].key == "buses");
    CHECK(problems[0].expected == "at most 100000 buses (the network size limit; raise it with --max-buses)");
    // With the default size limit the same text is refused by size first.
    CHECK(findProblem(problemsOf(text), "file too large").line == 0);
  }
  SECTION("CLI: --max-buses and --max-lines") {
    const std::string text = chainNetwork(20);  // 20 buses, 19 lines
    CHECK(validateRefuses(text, "error: too many buses (more than 10) (key 'buses')", {"--max-buses", "10"})
              .find(":14:") != std::string::npos);
    CHECK(validateRefuses(text, "error: too many lines (more than 5) (key 'lines')", {"--max-lines", "5"})
              .find(":30:") != std::string::npos);
    const ScratchDir dir{"hostile"};
    const std::string file = dir.write("chain.yaml", text);
    CHECK(runCli({"--max-buses", "20", "--max-lines", "19", "validate", file}).exit_code == 0);
    const auto zero = runCli({"--max-buses", "0", "validate", file});
    CHECK(zero.exit_code == 2);
    CHECK(zero.err.find("--max-buses, --max-lines: must be at least 1") != std::string::npos);
  }
  SECTION("limits count list items, so a nested 'buses' key elsewhere is not counted") {
    InputLimits limits;
    limits.max_buses = 3;
    const std::string text = edited("initial:", "other: {buses: [1, 2, 3, 4, 5]}\n    initial:");
    CHECK(findProblem(problemsOf(text, limits), "unknown key 'other'").line == 13);
  }
}

TEST_CASE("hostile: thousands of errors are cut to 100 and counted", "[io][hostile]") {
  std::string text = "cedplan: 1\nname: many\nbuses:\n";
  for (int b = 0; b < 5'000; ++b) text += "  - {id: " + std::to_string(b) + ", kind: inverter, R: -1}\n";
  const std::vector<Diagnostic> problems = problemsOf(text);
  REQUIRE(problems.size() == 101);
  CHECK(problems.back().what.find(" more problems not shown") != std::string::npos);
  CHECK(problems.back().expected == "a file with fewer errors (the first 100 are listed)");
}

TEST_CASE("hostile: disconnected and cyclic graphs get the errors and statuses of SPEC §11", "[io][hostile]") {
  SECTION("an island of buses is an input error naming an unreachable bus") {
    const std::string text = edited("  - {from: 2, to: 3, B: 2.0, pmax: 1.5}\n", "");
    const Diagnostic d = findProblem(problemsOf(text), "bus '3' cannot be reached from bus '1'");
    CHECK(d.line == 8);  // the lines list
    CHECK(d.key == "lines");
    validateRefuses(text, "bus '3' cannot be reached");
    const ScratchDir dir{"hostile"};
    CHECK(runCli({"bounds", dir.write("island.yaml", text)}).exit_code == 2);
  }
  SECTION("cycles of one and two lines are input errors") {
    validateRefuses(edited("{from: 2, to: 3,", "{from: 3, to: 3,"), "connects bus '3' to itself");
    validateRefuses(edited("{from: 2, to: 3,", "{from: 2, to: 1,"), "joins the same buses");
  }
  SECTION("a key-free cycle is a result, not an error: faithful bounds report unbounded_cycle") {
    const auto result = runCli({"bounds", sourcePath("examples/six_bus_meshed.yaml"), "--method", "faithful"});
    CHECK(result.exit_code == 0);
    CHECK(result.out.find("\"status\": \"unbounded_cycle\"") != std::string::npos);
    CHECK(result.out.find("\"satisficing\": false") != std::string::npos);
    // ... and design says why no configuration exists, with exit 1.
    const auto design = runCli({"design", sourcePath("examples/six_bus_meshed.yaml")});
    CHECK(design.exit_code == 1);
    CHECK(design.err.find("cedplan design: no valid configuration: ") == 0);
  }
}

TEST_CASE("hostile: YAML escapes that decode to control characters or bidi overrides are refused where they stand",
          "[io][hostile][terminal]") {
  // Issue 15 item 6: the raw bytes are clean, the decoded strings are not.
  struct Case {
    std::string from, to, code;
    int line;
  };
  const std::vector<Case> cases{
      {"name: hostile base", R"(name: "\e[2J\e[HFAKE VERDICT: valid")", "U+001B", 2},
      {"  - name: s", R"(  - name: "s\r\ncedplan: error: forged")", "U+000D", 11},
      {"{id: 1, kind: inverter", R"({id: "1\u202e", kind: inverter)", "U+202E", 4},
      {"name: hostile base", R"(name: "nul\0here")", "U+0000", 2},
      {"{id: 3, kind: network", R"({id: "3\u2066x", kind: network)", "U+2066", 6},
  };
  for (const Case& c : cases) {
    INFO(c.to);
    const Diagnostic d = findProblem(problemsOf(edited(c.from, c.to)), "control character " + c.code);
    CHECK(d.line == c.line);
    const std::string err = validateRefuses(edited(c.from, c.to), "control character " + c.code + " in a string");
    // Nothing raw reaches the terminal: no ESC, CR, NUL or bidi bytes in what validate prints.
    CHECK(err.find('\x1b') == std::string::npos);
    CHECK(err.find('\r') == std::string::npos);
    CHECK(err.find('\0') == std::string::npos);
    CHECK(err.find("\xE2\x80\xAE") == std::string::npos);
    CHECK(err.find("\xE2\x81\xA6") == std::string::npos);
    CHECK(err.find("FAKE VERDICT") == std::string::npos);  // refused, the forged text is not echoed raw
  }
}

TEST_CASE("hostile: a key holding an escape is reported with the escape written out", "[io][hostile][terminal]") {
  const std::string err = validateRefuses(edited("name: hostile base", "name: hostile base\n\"x\\e[31m\": 1"),
                                          "U+001B");
  CHECK(err.find('\x1b') == std::string::npos);
  CHECK(err.find("\\u001b") != std::string::npos);
}
