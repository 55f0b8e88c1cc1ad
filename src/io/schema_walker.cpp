#include "io/schema_walker.hpp"

#include <string_view>

namespace cedplan::io::detail {

namespace {

std::string article(const std::string& type) {
  if (type == "object") return "a mapping";
  if (type == "array") return "a list";
  if (type == "integer") return "an integer";
  if (type == "boolean") return "true or false";
  if (type == "null") return "nothing";
  return "a " + type;
}

}  // namespace

const nlohmann::ordered_json& SchemaWalker::resolve(const nlohmann::ordered_json& subschema) const {
  const nlohmann::ordered_json* current = &subschema;
  // Only local references of the form "#/definitions/<name>" occur in our schema.
  for (int hops = 0; hops < 8 && current->is_object() && current->contains("$ref"); ++hops) {
    const std::string ref = current->at("$ref").get<std::string>();
    constexpr std::string_view kPrefix = "#/definitions/";
    if (!ref.starts_with(kPrefix)) break;
    const auto& definitions = schema_.at("definitions");
    const auto it = definitions.find(ref.substr(kPrefix.size()));
    if (it == definitions.end()) break;
    current = &*it;
  }
  return *current;
}

const nlohmann::ordered_json* SchemaWalker::child(const nlohmann::ordered_json& subschema, const std::string& segment) const {
  const nlohmann::ordered_json& s = resolve(subschema);
  if (!s.is_object()) return nullptr;
  if (const auto p = s.find("properties"); p != s.end() && p->contains(segment)) return &resolve(p->at(segment));
  if (const auto items = s.find("items"); items != s.end() && items->is_object()) return &resolve(*items);
  if (const auto extra = s.find("additionalProperties"); extra != s.end() && extra->is_object())
    return &resolve(*extra);
  return nullptr;
}

const nlohmann::ordered_json* SchemaWalker::at(const DocumentPath& path) const {
  const nlohmann::ordered_json* current = &resolve(schema_);
  for (const std::string& segment : path) {
    current = child(*current, segment);
    if (current == nullptr) return nullptr;
  }
  return current;
}

std::vector<std::string> SchemaWalker::propertyNames(const nlohmann::ordered_json& subschema) const {
  std::vector<std::string> names;
  const nlohmann::ordered_json& s = resolve(subschema);
  if (const auto p = s.find("properties"); p != s.end())
    for (const auto& [name, unused] : p->items()) names.push_back(name);
  return names;
}

bool SchemaWalker::isProperty(const nlohmann::ordered_json& subschema, const std::string& key) const {
  const nlohmann::ordered_json& s = resolve(subschema);
  const auto p = s.find("properties");
  return p != s.end() && p->contains(key);
}

bool SchemaWalker::isRequired(const nlohmann::ordered_json& subschema, const std::string& key) const {
  const nlohmann::ordered_json& s = resolve(subschema);
  const auto r = s.find("required");
  if (r == s.end()) return false;
  for (const auto& name : *r)
    if (name == key) return true;
  return false;
}

std::vector<std::string> SchemaWalker::forbiddenFor(const nlohmann::ordered_json& subschema,
                                                    const std::string& kind_value) const {
  std::vector<std::string> forbidden;
  const nlohmann::ordered_json& s = resolve(subschema);
  const auto all_of = s.find("allOf");
  if (all_of == s.end()) return forbidden;
  for (const auto& branch : *all_of) {
    const auto condition = branch.find("if");
    const auto then = branch.find("then");
    if (condition == branch.end() || then == branch.end()) continue;
    if (!condition->is_object() || !then->is_object()) continue;
    const auto condition_properties = condition->find("properties");
    if (condition_properties == condition->end() || !condition_properties->contains("kind")) continue;
    const nlohmann::ordered_json& kind_schema = condition_properties->at("kind");
    if (!kind_schema.is_object() || !kind_schema.contains("const") || kind_schema.at("const") != kind_value) continue;
    const auto then_properties = then->find("properties");
    if (then_properties == then->end()) continue;
    for (const auto& [name, value] : then_properties->items())
      if (value.is_boolean() && !value.get<bool>()) forbidden.push_back(name);
  }
  return forbidden;
}

std::string SchemaWalker::describe(const nlohmann::ordered_json& subschema, const std::string& key) const {
  const nlohmann::ordered_json* property = child(subschema, key);
  if (property == nullptr || !property->is_object()) return "";
  return property->value("description", std::string());
}

std::string describeTypes(const nlohmann::ordered_json& subschema) {
  if (!subschema.is_object() || !subschema.contains("type")) return "a value";
  const nlohmann::ordered_json& type = subschema.at("type");
  if (type.is_string()) return article(type.get<std::string>());
  std::string text;
  for (std::size_t i = 0; i < type.size(); ++i) {
    if (i > 0) text += i + 1 == type.size() ? " or " : ", ";
    text += article(type[i].get<std::string>());
  }
  return text;
}

}  // namespace cedplan::io::detail
