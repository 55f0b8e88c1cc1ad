// The plain YAML reader (issue 13 item 3) against yaml-cpp's event parser: on every example, every
// bad-corpus and fuzz file, generated networks and hand-made variations, the tree (every node, its
// position, every key and its position) and the problems are the same whichever reads first.
#include <catch2/catch.hpp>

#include <yaml-cpp/eventhandler.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cedplan/io/network_yaml_writer.hpp"
#include "cedplan/model/network_generator.hpp"
#include "io/plain_yaml_reader.hpp"
#include "io/yaml_tree.hpp"

using namespace cedplan;
using namespace cedplan::io::detail;

namespace {

const std::filesystem::path kSource(CEDPLAN_SOURCE_DIR);

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void requireSameNode(const YamlNode& a, const YamlNode& b, const std::string& where) {
  INFO("at " << where << " (line " << b.position.line << ", column " << b.position.column << ")");
  REQUIRE(a.kind == b.kind);
  REQUIRE(a.position.line == b.position.line);
  REQUIRE(a.position.column == b.position.column);
  REQUIRE(a.expanded_size == b.expanded_size);
  REQUIRE(a.scalar_type == b.scalar_type);
  REQUIRE(a.text == b.text);
  REQUIRE(a.bool_value == b.bool_value);
  REQUIRE(a.int_value == b.int_value);
  REQUIRE((a.float_value == b.float_value || (a.float_value != a.float_value && b.float_value != b.float_value)));
  REQUIRE(a.items.size() == b.items.size());
  for (std::size_t i = 0; i < a.items.size(); ++i) requireSameNode(*a.items[i], *b.items[i], where + "[" + std::to_string(i) + "]");
  REQUIRE(a.members.size() == b.members.size());
  for (std::size_t i = 0; i < a.members.size(); ++i) {
    REQUIRE(a.members[i].key == b.members[i].key);
    REQUIRE(a.members[i].key_position.line == b.members[i].key_position.line);
    REQUIRE(a.members[i].key_position.column == b.members[i].key_position.column);
    requireSameNode(*a.members[i].value, *b.members[i].value, where + "." + std::string(a.members[i].key));
  }
}

void requireSameTree(const std::string& text, const std::string& name) {
  INFO(name);
  const YamlTree plain_first = parseYamlTree(text);
  const YamlTree event_parser = parseYamlTree(text, {}, YamlReading::EventParserOnly);
  REQUIRE(plain_first.problems.size() == event_parser.problems.size());
  for (std::size_t i = 0; i < plain_first.problems.size(); ++i) {
    CHECK(plain_first.problems[i].what == event_parser.problems[i].what);
    CHECK(plain_first.problems[i].key == event_parser.problems[i].key);
    CHECK(plain_first.problems[i].position.line == event_parser.problems[i].position.line);
    CHECK(plain_first.problems[i].position.column == event_parser.problems[i].position.column);
  }
  REQUIRE((plain_first.root == nullptr) == (event_parser.root == nullptr));
  if (plain_first.root) requireSameNode(*plain_first.root, *event_parser.root, "root");
}

struct IgnoreEvents final : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

bool inPlainSubset(const std::string& text) {
  IgnoreEvents ignore;
  return readPlainYaml(text, ignore);
}

}  // namespace

TEST_CASE("plain reader: the examples read to the same tree, by the plain reader", "[io][plain_yaml]") {
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "examples")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = readText(entry.path());
    requireSameTree(text, entry.path().filename().string());
  }
}

TEST_CASE("plain reader: generated and written networks read to the same tree, by the plain reader", "[io][plain_yaml]") {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    NetworkGeneratorOptions options;
    options.buses = 5 + 20 * seed;
    options.extra_lines = seed * 3;
    options.infinite_bus = seed % 2 == 0;
    const std::string text = cedplan::io::writeNetworkYaml(generateNetwork(options, seed));
    INFO("seed " << seed);
    CHECK(inPlainSubset(text));
    requireSameTree(text, "generated");
  }
}

TEST_CASE("plain reader: every bad-corpus and fuzz file gives the same tree and problems", "[io][plain_yaml]") {
  int files = 0;
  for (const char* folder : {"bad", "fuzz"}) {
    const std::filesystem::path dir = kSource / "tests" / "data" / folder;
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      requireSameTree(readText(entry.path()), entry.path().string());
      ++files;
    }
  }
  CHECK(files > 10);
}

TEST_CASE("plain reader: hand-made texts in and out of its subset give the same tree", "[io][plain_yaml]") {
  const std::vector<std::string> texts = {
      "cedplan: 1\nname: x\n",
      "# comment\ncedplan: 1\n\n   # indented comment\nname: \"quoted\"\nother: 'single'\n",
      "a:\n  - {id: 1, kind: inverter, R: 0.3}\n  - {id: 2, x: [1, 2, 3], y: {}}\n  - []\nb: -1.5\n",
      "a:\n- 1\n- 2\n",                      // a list at its key's indentation (yaml-cpp only)
      "a:\n  - x: 1\n    y: 2\n  - z: 3\n",   // compact mappings in a list
      "a:\n  b:\n    c: 1\n  d: 2\ne: 3\n",
      "a: 1   \nb:    2\n",                    // trailing and inner spaces
      "a : 1\n",
      "a: 1 # trailing comment\n",
      "a: null\nb: ~\nc:\n",
      "a: &x 1\nb: *x\n",
      "a: !!str 1\n",
      "a: \"esc\\n\"\n",
      "a: 'it''s'\n",
      "a: {b: 1,\n  c: 2}\n",
      "a: multi\n  line\n",
      "a: 1\na: 2\n",                         // duplicate key: yaml-cpp's path reports it
      "a: [1, 2,]\n",
      "a: {b: 1, b: 2}\n",
      "- 1\n- 2\n",
      "---\na: 1\n",
      "a: 1\n---\nb: 2\n",
      "a: 1\n  b: 2\n",
      "a:\n  b: 1\n c: 2\n",
      "a: \"unterminated\n",
      "a: {b: [1, {c: 2}]}\n",
      "a: 12:30\n",
      "a: -\n",
      "a: - 1\n",
      "a: b: c\n",
      "a: \"x\" y\n",
      "\"a\": 1\n",
      "a: 0x1F\nb: 0o17\nc: .inf\nd: -.inf\ne: .nan\nf: true\ng: False\nh: 1e3\n",
      "a: \xc3\xa9\n",
      "a:\tb\n",
      "a: 1\r\nb: 2\r\n",
      "cedplan: 1\nbuses:\n  - {id: 1, kind: infinite}\nlines: []\nscenarios:\n  - name: s\n    duration: 1\n"
      "    initial:\n      pref: {1: 0.5}\n    steps:\n      - at: 0.5\n        pload: {1: 0.2}\n      - at: 0.7\n",
  };
  for (const std::string& text : texts) requireSameTree(text, text);
  CHECK(inPlainSubset(texts[0]));
  CHECK(inPlainSubset(texts[2]));
  CHECK(inPlainSubset(texts[4]));
  CHECK_FALSE(inPlainSubset(texts[10]));  // an anchor
}

TEST_CASE("plain reader: randomly mutated network files give the same tree and problems", "[io][plain_yaml]") {
  // Differential check: whatever the plain reader accepts must read exactly as yaml-cpp reads it.
  NetworkGeneratorOptions options;
  options.buses = 12;
  options.extra_lines = 3;
  const std::vector<std::string> bases = {readText(kSource / "examples" / "six_bus_radial.yaml"),
                                          readText(kSource / "examples" / "grid_tied3.yaml"),
                                          cedplan::io::writeNetworkYaml(generateNetwork(options, 7))};
  const std::string alphabet = " :,-{}[]#'\"\n\tab1.&*!?|>~";
  std::mt19937_64 rng(2026);
  int accepted = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    std::string text = bases[static_cast<std::size_t>(trial) % bases.size()];
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 4) {
        case 0: text.erase(at, 1); break;
        case 1: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
        case 2: text[at] = alphabet[rng() % alphabet.size()]; break;
        default: {  // duplicate the line holding `at`
          const std::size_t begin = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
          const std::size_t end = text.find('\n', at) == std::string::npos ? text.size() : text.find('\n', at) + 1;
          text.insert(begin, text.substr(begin, end - begin));
        }
      }
    }
    if (inPlainSubset(text)) ++accepted;
    requireSameTree(text, "trial " + std::to_string(trial) + ":\n" + text);
  }
  CHECK(accepted > 300);  // the plain reader was exercised, not only yaml-cpp
}
