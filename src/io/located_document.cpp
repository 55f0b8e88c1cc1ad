#include "io/located_document.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cedplan::io::detail {

namespace {

bool isIndex(const std::string& segment) {
  return !segment.empty() && std::all_of(segment.begin(), segment.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

// Mappings up to this size are searched member by member.
constexpr std::size_t kLinearSearchMembers = 16;

PathIndex::PathIndex(const YamlNode* root) : root_(root) {
  if (root_ != nullptr) indexLargeMappings(*root_);
}

void PathIndex::indexLargeMappings(const YamlNode& node) {
  // Iterative: a document nests at most kMaxNestingDepth levels, but the stack is explicit anyway.
  std::vector<const YamlNode*> pending{&node};
  while (!pending.empty()) {
    const YamlNode* current = pending.back();
    pending.pop_back();
    if (current->kind == YamlNode::Kind::Mapping && current->members.size() > kLinearSearchMembers) {
      auto& keys = large_mappings_[current];
      if (keys.empty()) {
        keys.reserve(current->members.size());
        for (std::size_t i = 0; i < current->members.size(); ++i) keys.emplace(current->members[i].key, i);
      } else {
        continue;  // an alias to a mapping already indexed
      }
    }
    for (const YamlNode* item : current->items) pending.push_back(item);
    for (const YamlMember& m : current->members) pending.push_back(m.value);
  }
}

const YamlMember* PathIndex::member(const YamlNode& mapping, std::string_view key) const {
  if (const auto large = large_mappings_.find(&mapping); large != large_mappings_.end()) {
    const auto it = large->second.find(key);
    return it == large->second.end() ? nullptr : &mapping.members[it->second];
  }
  for (const YamlMember& m : mapping.members)
    if (m.key == key) return &m;
  return nullptr;
}

std::optional<PathIndex::Entry> PathIndex::find(const DocumentPath& path) const {
  if (root_ == nullptr) return std::nullopt;
  Entry entry{root_, false, {}};
  for (const std::string& segment : path) {
    const YamlNode& node = *entry.node;
    if (node.kind == YamlNode::Kind::Sequence) {
      // Items are named by their index as std::to_string writes it.
      if (!isIndex(segment) || (segment.size() > 1 && segment[0] == '0') || segment.size() > 18) return std::nullopt;
      const std::size_t i = std::stoull(segment);
      if (i >= node.items.size()) return std::nullopt;
      entry = {node.items[i], false, {}};
    } else if (node.kind == YamlNode::Kind::Mapping) {
      const YamlMember* m = member(node, segment);
      if (m == nullptr) return std::nullopt;
      entry = {m->value, true, m->key_position};
    } else {
      return std::nullopt;
    }
  }
  return entry;
}

Position PathIndex::position(const DocumentPath& path, Anchor anchor) const {
  DocumentPath prefix = path;
  while (true) {
    if (const std::optional<Entry> entry = find(prefix)) {
      const bool exact = prefix.size() == path.size();
      const Anchor use = exact ? anchor : Anchor::Element;
      const bool is_container = entry->node->kind != YamlNode::Kind::Scalar;
      const bool is_null = entry->node->kind == YamlNode::Kind::Scalar && entry->node->scalar_type == ScalarType::Null;
      if (entry->has_key && (use == Anchor::Key || is_null || (use == Anchor::Element && is_container)))
        return entry->key_position;  // an empty value's mark is the next token's: use the key
      return entry->node->position;
    }
    if (prefix.empty()) return {1, 1};
    prefix.pop_back();
  }
}

std::string PathIndex::keyText(const DocumentPath& path) const {
  std::string text;
  DocumentPath prefix;
  for (const std::string& segment : path) {
    const std::optional<Entry> parent = find(prefix);
    const bool in_sequence = parent.has_value() ? parent->node->kind == YamlNode::Kind::Sequence : isIndex(segment);
    if (in_sequence) {
      text += '[' + segment + ']';
    } else {
      if (!text.empty()) text += '.';
      text += segment;
    }
    prefix.push_back(segment);
  }
  return text;
}

namespace {

// The .nan/.inf scalars of the tree, in document order, each with its path.
class NonFiniteFinder {
 public:
  explicit NonFiniteFinder(LocatedDocument& document) : document_(document) {}

  void visit(const YamlNode& node) {
    switch (node.kind) {
      case YamlNode::Kind::Sequence:
        for (std::size_t i = 0; i < node.items.size(); ++i) {
          path_.push_back({{}, i, true});
          visit(*node.items[i]);
          path_.pop_back();
        }
        return;
      case YamlNode::Kind::Mapping:
        for (const YamlMember& member : node.members) {
          path_.push_back({member.key, 0, false});
          visit(*member.value);
          path_.pop_back();
        }
        return;
      case YamlNode::Kind::Scalar:
        if (node.scalar_type == ScalarType::Float && !std::isfinite(node.float_value)) report(node);
        return;
    }
  }

 private:
  struct Segment {
    std::string_view key;
    std::size_t index = 0;
    bool is_index = false;
  };

  void report(const YamlNode& node) {
    DocumentPath path;
    path.reserve(path_.size());
    for (const Segment& segment : path_)
      path.push_back(segment.is_index ? std::to_string(segment.index) : std::string(segment.key));
    document_.problems.push_back({document_.index.position(path, PathIndex::Anchor::Value),
                                  "value " + std::string(node.text) + " is not a finite number",
                                  document_.index.keyText(path),
                                  "a finite number (NaN and infinities are not accepted in input files)"});
    document_.non_finite_paths.push_back(std::move(path));
  }

  LocatedDocument& document_;
  std::vector<Segment> path_;
};

}  // namespace

LocatedDocument locateDocument(YamlTree tree) {
  LocatedDocument document;
  document.tree = std::move(tree);
  if (document.root() == nullptr) return document;
  document.index = PathIndex(document.root());
  NonFiniteFinder(document).visit(*document.root());
  return document;
}

const YamlNode* memberValue(const YamlNode* mapping, std::string_view key) {
  if (mapping == nullptr || mapping->kind != YamlNode::Kind::Mapping) return nullptr;
  for (const YamlMember& m : mapping->members)
    if (m.key == key) return m.value;
  return nullptr;
}

bool startsWith(const DocumentPath& path, const DocumentPath& prefix) {
  return prefix.size() <= path.size() && std::equal(prefix.begin(), prefix.end(), path.begin());
}

}  // namespace cedplan::io::detail
