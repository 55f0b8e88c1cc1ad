#pragma once
// The YAML tree as the document every later stage reads (the schema check through a valijson
// adapter, schema_adapter.hpp; the network builder), with an index from every document path back
// to its position in the file.
#include <cstddef>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/source_position.hpp"
#include "io/yaml_tree.hpp"

namespace cedplan::io::detail {

// Paths are resolved by walking the located tree (lists by index, mappings by key), so that the
// index costs nothing per node: only large mappings (scenario injections of every bus) keep a
// hash of their keys.
class PathIndex {
 public:
  struct Entry {
    const YamlNode* node = nullptr;
    bool has_key = false;  // a mapping member (else a sequence item or the root)
    Position key_position;
  };
  enum class Anchor {
    Key,      // the key itself (unknown or forbidden keys)
    Value,    // the value (wrong type, out of range)
    Element,  // the element as a whole (missing keys, semantic problems)
  };

  explicit PathIndex(const YamlNode* root = nullptr);
  [[nodiscard]] std::optional<Entry> find(const DocumentPath& path) const;
  // Position of `path`, or of its longest existing prefix as an element.
  [[nodiscard]] Position position(const DocumentPath& path, Anchor anchor) const;
  // User-facing key path: buses[2].R, scenarios[0].initial.pref.3
  [[nodiscard]] std::string keyText(const DocumentPath& path) const;

  // The member of `mapping` with this key, or nullptr.
  [[nodiscard]] const YamlMember* member(const YamlNode& mapping, std::string_view key) const;

 private:
  void indexLargeMappings(const YamlNode& node);

  const YamlNode* root_ = nullptr;
  // Member position by key, for mappings of more than kLinearSearchMembers members.
  std::unordered_map<const YamlNode*, std::unordered_map<std::string_view, std::size_t>> large_mappings_;
};

struct LocatedDocument {
  YamlTree tree;  // keeps the nodes referenced by `index` alive
  PathIndex index;
  std::vector<LocatedProblem> problems;        // non-finite numbers
  std::vector<DocumentPath> non_finite_paths;  // their paths (read as strings by the schema check)

  [[nodiscard]] const YamlNode* root() const { return tree.root; }
};

// The JSON view of a node (the schema check's and the builder's): null, booleans, 64-bit
// integers, finite numbers, strings (a .nan/.inf scalar is its text), arrays and objects.
[[nodiscard]] inline bool isFiniteFloat(const YamlNode& node) {
  return node.kind == YamlNode::Kind::Scalar && node.scalar_type == ScalarType::Float && std::isfinite(node.float_value);
}
[[nodiscard]] inline bool isJsonString(const YamlNode& node) {
  return node.kind == YamlNode::Kind::Scalar &&
         (node.scalar_type == ScalarType::String || (node.scalar_type == ScalarType::Float && !isFiniteFloat(node)));
}
[[nodiscard]] inline bool isScalarOf(const YamlNode& node, ScalarType type) {
  return node.kind == YamlNode::Kind::Scalar && node.scalar_type == type;
}

// Indexes the tree; .nan/.inf scalars become problems.
[[nodiscard]] LocatedDocument locateDocument(YamlTree tree);

// The value of `mapping`'s member `key` if `mapping` is a mapping that has it, or nullptr.
[[nodiscard]] const YamlNode* memberValue(const YamlNode* mapping, std::string_view key);

// True when `prefix` is a prefix of (or equal to) `path`.
[[nodiscard]] bool startsWith(const DocumentPath& path, const DocumentPath& prefix);

}  // namespace cedplan::io::detail
