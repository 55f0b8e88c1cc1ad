#pragma once
// A YAML document as a tree whose every node keeps its position, built from yaml-cpp's
// event parser (not YAML::Load) so that duplicate keys, alias bombs, self-referential
// aliases, deep nesting and extra documents are caught and located.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cedplan/io/input_limits.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

// YAML 1.2 core schema types; quoted scalars are always strings.
enum class ScalarType { Null, Bool, Int, Float, String };

struct YamlNode;
using YamlNodePtr = std::shared_ptr<const YamlNode>;  // shared: an alias reuses its anchor's node

struct YamlMember {
  std::string key;  // canonical key text (an integer key is its decimal value)
  Position key_position;
  YamlNodePtr value;
};

struct YamlNode {
  enum class Kind { Scalar, Sequence, Mapping };
  Kind kind = Kind::Scalar;
  Position position;
  std::size_t expanded_size = 1;  // nodes in this subtree with aliases expanded

  // Scalars
  ScalarType scalar_type = ScalarType::Null;
  std::string text;  // the scalar as written (after YAML unescaping)
  bool bool_value = false;
  std::int64_t int_value = 0;
  double float_value = 0.0;

  std::vector<YamlNodePtr> items;    // Sequence
  std::vector<YamlMember> members;   // Mapping, in input order, duplicates dropped
};

struct YamlTree {
  YamlNodePtr root;                       // null when the text holds no usable document
  std::vector<LocatedProblem> problems;   // every problem found while reading
};

// How parseYamlTree reads: the plain reader first (plain_yaml_reader.hpp; the same tree, ~20x
// faster) and yaml-cpp's event parser when the text leaves its subset or has any problem, or
// yaml-cpp's event parser only (for tests comparing the two).
enum class YamlReading { PlainFirst, EventParserOnly };

// Reads the first document of `text`; never throws. Stops at the first of: more nodes than
// maxDocumentNodes(limits) (aliases expanded), more than limits.max_buses items under the
// top-level 'buses' or limits.max_lines under 'lines', nesting deeper than kMaxNestingDepth.
[[nodiscard]] YamlTree parseYamlTree(std::string_view text, const InputLimits& limits = {},
                                     YamlReading reading = YamlReading::PlainFirst);

// "string \"abc\"", "number 1.5", "a mapping", ... for messages.
[[nodiscard]] std::string describeValue(const YamlNode& node);

}  // namespace cedplan::io::detail
