#include "io/document_json.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cedplan::io::detail {

namespace {

class Converter {
 public:
  explicit Converter(JsonDocument& document) : document_(document) {}

  nlohmann::json convert(const YamlNode& node, DocumentPath& path) {
    switch (node.kind) {
      case YamlNode::Kind::Sequence: {
        nlohmann::json array = nlohmann::json::array();
        for (std::size_t i = 0; i < node.items.size(); ++i) {
          path.push_back(std::to_string(i));
          document_.index.add(path, {node.items[i].get(), false, {}});
          array.push_back(convert(*node.items[i], path));
          path.pop_back();
        }
        return array;
      }
      case YamlNode::Kind::Mapping: {
        nlohmann::json object = nlohmann::json::object();
        for (const YamlMember& member : node.members) {
          path.push_back(member.key);
          document_.index.add(path, {member.value.get(), true, member.key_position});
          object[member.key] = convert(*member.value, path);
          path.pop_back();
        }
        return object;
      }
      case YamlNode::Kind::Scalar: return scalar(node, path);
    }
    return nullptr;
  }

 private:
  nlohmann::json scalar(const YamlNode& node, const DocumentPath& path) {
    switch (node.scalar_type) {
      case ScalarType::Null: return nullptr;
      case ScalarType::Bool: return node.bool_value;
      case ScalarType::Int: return node.int_value;
      case ScalarType::String: return node.text;
      case ScalarType::Float:
        if (std::isfinite(node.float_value)) return node.float_value;
        document_.problems.push_back({document_.index.position(path, PathIndex::Anchor::Value),
                                      "value " + node.text + " is not a finite number",
                                      document_.index.keyText(path),
                                      "a finite number (NaN and infinities are not accepted in input files)"});
        document_.non_finite_paths.push_back(path);
        return node.text;  // placeholder; schema errors at this path are suppressed
    }
    return nullptr;
  }

  JsonDocument& document_;
};

bool isIndex(const std::string& segment) {
  return !segment.empty() && std::all_of(segment.begin(), segment.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

const PathIndex::Entry* PathIndex::find(const DocumentPath& path) const {
  const auto it = entries_.find(path);
  return it == entries_.end() ? nullptr : &it->second;
}

Position PathIndex::position(const DocumentPath& path, Anchor anchor) const {
  DocumentPath prefix = path;
  while (true) {
    if (const Entry* entry = find(prefix)) {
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
    const Entry* parent = find(prefix);
    const bool in_sequence = parent != nullptr ? parent->node->kind == YamlNode::Kind::Sequence : isIndex(segment);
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

JsonDocument toJsonDocument(YamlNodePtr root) {
  JsonDocument document;
  document.root = std::move(root);
  if (!document.root) return document;
  document.index.add({}, {document.root.get(), false, {}});
  DocumentPath path;
  Converter converter(document);
  document.json = converter.convert(*document.root, path);
  return document;
}

bool startsWith(const DocumentPath& path, const DocumentPath& prefix) {
  return prefix.size() <= path.size() && std::equal(prefix.begin(), prefix.end(), path.begin());
}

}  // namespace cedplan::io::detail
