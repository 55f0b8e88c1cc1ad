#pragma once
// Turns valijson's generic error descriptions into specific, located messages:
//   unknown key 'Rr' -> expected one of id, kind, V, R, ...
//   wrong type -> expected a number, got string "abc"
//   missing required key 'pmax' -> what pmax is
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "io/located_document.hpp"
#include "io/schema_walker.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

struct RawSchemaError {
  DocumentPath path;        // where valijson found it
  std::string description;  // valijson's text
};

struct SchemaProblem {
  DocumentPath path;  // the offending key
  LocatedProblem problem;
};

class SchemaMessages {
 public:
  SchemaMessages(const nlohmann::ordered_json& schema, const LocatedDocument& document,
                 const std::vector<RawSchemaError>& all);

  // Zero or more problems for one valijson error; summary errors are dropped
  // when a more specific one exists.
  [[nodiscard]] std::vector<SchemaProblem> rewrite(const RawSchemaError& error) const;

 private:
  [[nodiscard]] const YamlNode* valueAt(const DocumentPath& path) const;
  [[nodiscard]] std::string busKindAt(const DocumentPath& path) const;  // "" unless a bus with a kind
  [[nodiscard]] bool underNonFinite(const DocumentPath& path) const;
  [[nodiscard]] bool hasErrorBelow(const DocumentPath& path) const;
  [[nodiscard]] SchemaProblem located(DocumentPath path, PathIndex::Anchor anchor, std::string what,
                                      std::string expected) const;

  [[nodiscard]] std::vector<SchemaProblem> unknownKeys(const DocumentPath& object_path) const;
  [[nodiscard]] SchemaProblem forbiddenKey(const DocumentPath& object_path, const std::string& key) const;
  [[nodiscard]] SchemaProblem missingKey(const DocumentPath& object_path, const std::string& key) const;
  [[nodiscard]] SchemaProblem wrongType(const DocumentPath& path) const;
  [[nodiscard]] SchemaProblem outOfRange(const DocumentPath& path) const;
  [[nodiscard]] SchemaProblem notInEnum(const DocumentPath& path) const;
  [[nodiscard]] SchemaProblem notConst(const DocumentPath& path) const;
  [[nodiscard]] SchemaProblem tooFewItems(const DocumentPath& path) const;

  SchemaWalker walker_;
  const LocatedDocument& document_;
  std::set<DocumentPath> error_paths_;  // of all valijson errors, for prefix queries
};

}  // namespace cedplan::io::detail
