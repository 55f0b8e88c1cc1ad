#pragma once
// A YAML document as a tree whose every node keeps its position, built from parser events (the
// plain reader's or yaml-cpp's event parser, not YAML::Load) so that duplicate keys, alias bombs,
// self-referential aliases, deep nesting and extra documents are caught and located.
#include <cstdint>
#include <memory>
#include <memory_resource>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cedplan/io/input_limits.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

// YAML 1.2 core schema types; quoted scalars are always strings.
enum class ScalarType : std::uint8_t { Null, Bool, Int, Float, String };

struct YamlNode;

struct YamlMember {
  std::string_view key;  // canonical key text (an integer key is its decimal value)
  Position key_position;
  const YamlNode* value = nullptr;
};

// Plain data whose text and child arrays live in the tree's YamlStorage; an alias is a second
// pointer to its anchor's node.
struct YamlNode {
  enum class Kind : std::uint8_t { Scalar, Sequence, Mapping };
  Kind kind = Kind::Scalar;
  ScalarType scalar_type = ScalarType::Null;
  bool bool_value = false;
  Position position;
  std::size_t expanded_size = 1;  // nodes in this subtree with aliases expanded

  // Scalars
  std::string_view text;  // the scalar as written (after YAML unescaping)
  std::int64_t int_value = 0;
  double float_value = 0.0;

  std::span<const YamlNode* const> items;  // Sequence
  std::span<const YamlMember> members;     // Mapping, in input order, duplicates dropped
};

// Every node, child array and scalar text of one tree, in one arena: a 10,000-bus file is a few
// large blocks instead of ~10^6 small allocations, and it is freed at once.
class YamlStorage {
 public:
  explicit YamlStorage(std::size_t text_size);
  YamlStorage(const YamlStorage&) = delete;
  YamlStorage& operator=(const YamlStorage&) = delete;

  [[nodiscard]] std::string_view copyText(std::string_view text);
  [[nodiscard]] const YamlNode* add(const YamlNode& node);
  template <class T>
  [[nodiscard]] std::span<const T> copyArray(const std::vector<T>& values) {
    if (values.empty()) return {};
    T* copy = static_cast<T*>(arena_.allocate(values.size() * sizeof(T), alignof(T)));
    std::uninitialized_copy(values.begin(), values.end(), copy);
    return {copy, values.size()};
  }

 private:
  std::pmr::monotonic_buffer_resource arena_;
};

static_assert(std::is_trivially_destructible_v<YamlNode> && std::is_trivially_destructible_v<YamlMember>,
              "nodes in the arena are never destroyed one by one");

struct YamlTree {
  std::shared_ptr<const YamlStorage> storage;  // owns the nodes
  const YamlNode* root = nullptr;              // null when the text holds no usable document
  std::vector<LocatedProblem> problems;        // every problem found while reading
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
