#pragma once
// Navigation in the JSON Schema along a document path, to phrase validation errors with
// what the schema expects at that place (allowed keys, types, bounds, descriptions).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/source_position.hpp"

namespace cedplan::io::detail {

class SchemaWalker {
 public:
  explicit SchemaWalker(const nlohmann::ordered_json& schema) : schema_(schema) {}

  // Subschema describing the value at `path` ($ref followed), or nullptr.
  [[nodiscard]] const nlohmann::ordered_json* at(const DocumentPath& path) const;
  // Keys listed under "properties" of an object schema, in schema order (hence ordered_json).
  [[nodiscard]] std::vector<std::string> propertyNames(const nlohmann::ordered_json& subschema) const;
  [[nodiscard]] bool isProperty(const nlohmann::ordered_json& subschema, const std::string& key) const;
  [[nodiscard]] bool isRequired(const nlohmann::ordered_json& subschema, const std::string& key) const;
  // Keys that an if/then branch on `kind == kind_value` forbids (schema `false`).
  [[nodiscard]] std::vector<std::string> forbiddenFor(const nlohmann::ordered_json& subschema,
                                                      const std::string& kind_value) const;
  // The "description" of property `key`, or "".
  [[nodiscard]] std::string describe(const nlohmann::ordered_json& subschema, const std::string& key) const;

 private:
  [[nodiscard]] const nlohmann::ordered_json& resolve(const nlohmann::ordered_json& subschema) const;
  [[nodiscard]] const nlohmann::ordered_json* child(const nlohmann::ordered_json& subschema, const std::string& segment) const;

  const nlohmann::ordered_json& schema_;
};

// "a number", "a string or an integer" from a schema's "type".
[[nodiscard]] std::string describeTypes(const nlohmann::ordered_json& subschema);

}  // namespace cedplan::io::detail
