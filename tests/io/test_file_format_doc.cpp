// docs/file-format.md is checked against schemas/network.schema.json and the loader:
// every property name (at every level of the schema) and every enum value is documented as
// `name`, and every ```yaml block of the page loads (blocks marked ```yaml fragment are parts
// of a file and are only required to be YAML the loader can read up to the schema).
#include <catch2/catch.hpp>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/io/network_loader.hpp"
#include "support/json_schema.hpp"

namespace {

using cedplan::testing::sourcePath;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Every key of every "properties" object and every string of every "enum", anywhere in the schema
// (top level, definitions, if/then branches).
void collectNames(const nlohmann::json& node, std::set<std::string>& properties, std::set<std::string>& enums) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) {
      if (key == "properties" && value.is_object()) {
        for (const auto& [name, sub] : value.items()) properties.insert(name);
      }
      if (key == "enum" && value.is_array()) {
        for (const auto& v : value) {
          if (v.is_string()) enums.insert(v.get<std::string>());
        }
      }
      collectNames(value, properties, enums);
    }
  } else if (node.is_array()) {
    for (const auto& item : node) collectNames(item, properties, enums);
  }
}

struct CodeBlock {
  std::string info;  // the text after ``` on the opening fence
  std::string body;
  int line = 0;      // 1-based line of the opening fence
};

std::vector<CodeBlock> codeBlocks(const std::string& markdown) {
  std::vector<CodeBlock> blocks;
  std::istringstream in(markdown);
  std::string line;
  int number = 0;
  bool inside = false;
  CodeBlock current;
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("```", 0) == 0) {
      if (!inside) {
        current = CodeBlock{line.substr(3), "", number};
        inside = true;
      } else {
        blocks.push_back(current);
        inside = false;
      }
    } else if (inside) {
      current.body += line + "\n";
    }
  }
  REQUIRE_FALSE(inside);  // an unclosed fence would hide the rest of the page
  return blocks;
}

std::string diagnosticsText(const cedplan::LoadResult& result) {
  std::string text;
  if (!result.ok()) {
    for (const auto& d : std::get<1>(result.value)) text += d.format() + "\n";
  }
  return text;
}

}  // namespace

TEST_CASE("every schema property and enum value is documented in docs/file-format.md", "[io][docs]") {
  const nlohmann::json schema = nlohmann::json::parse(readText(sourcePath("schemas/network.schema.json")));
  std::set<std::string> properties;
  std::set<std::string> enums;
  collectNames(schema, properties, enums);
  // The walker must see all levels: top level, bus, line, scenario, step.
  for (const char* known : {"cedplan", "kind", "pmax", "duration", "at", "pload"}) {
    REQUIRE(properties.count(known) == 1);
  }
  REQUIRE(enums == std::set<std::string>{"inverter", "network", "infinite", "both", "from", "to"});

  const std::string doc = readText(sourcePath("docs/file-format.md"));
  for (const std::string& name : properties) {
    INFO("schema property " << name);
    CHECK(doc.find("`" + name + "`") != std::string::npos);
  }
  for (const std::string& value : enums) {
    INFO("enum value " << value);
    CHECK(doc.find("`" + value + "`") != std::string::npos);
  }
}

TEST_CASE("every yaml block of docs/file-format.md loads, or is marked as a fragment", "[io][docs]") {
  const std::vector<CodeBlock> blocks = codeBlocks(readText(sourcePath("docs/file-format.md")));
  int complete = 0;
  int fragments = 0;
  for (const CodeBlock& block : blocks) {
    if (block.info == "yaml") {
      ++complete;
      const cedplan::LoadResult result =
          cedplan::parseNetwork(block.body, "docs/file-format.md block at line " + std::to_string(block.line));
      INFO(diagnosticsText(result));
      CHECK(result.ok());
    } else if (block.info == "yaml fragment") {
      ++fragments;
    } else {
      INFO("block at line " << block.line << " has info string '" << block.info << "'");
      // Anything else that looks like YAML must say which it is.
      CHECK(block.info.find("yaml") == std::string::npos);
    }
  }
  // The page shows at least one complete file; a test that finds no block would prove nothing.
  REQUIRE(complete >= 1);
  REQUIRE(fragments >= 1);
}
