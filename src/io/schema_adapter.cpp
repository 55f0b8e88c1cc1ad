#include "io/schema_adapter.hpp"

namespace cedplan::io::detail {

nlohmann::json toJson(const YamlNode& node) {
  switch (node.kind) {
    case YamlNode::Kind::Sequence: {
      nlohmann::json array = nlohmann::json::array();
      for (const YamlNode* item : node.items) array.push_back(toJson(*item));
      return array;
    }
    case YamlNode::Kind::Mapping: {
      nlohmann::json object = nlohmann::json::object();
      for (const YamlMember& member : node.members) object[std::string(member.key)] = toJson(*member.value);
      return object;
    }
    case YamlNode::Kind::Scalar: break;
  }
  if (isJsonString(node)) return std::string(node.text);
  switch (node.scalar_type) {
    case ScalarType::Bool: return node.bool_value;
    case ScalarType::Int: return node.int_value;
    case ScalarType::Float: return node.float_value;
    case ScalarType::Null:
    case ScalarType::String: break;
  }
  return nullptr;
}

}  // namespace cedplan::io::detail
