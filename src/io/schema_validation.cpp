#include "io/schema_validation.hpp"

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include <algorithm>
#include <exception>
#include <set>
#include <string>
#include <utility>

#include "io/embedded_schema.hpp"
#include "io/schema_adapter.hpp"
#include "io/schema_message.hpp"

namespace cedplan::io::detail {

namespace {

// valijson contexts look like {"<root>", "[buses]", "[0]", "[R]"}.
DocumentPath toDocumentPath(const std::vector<std::string>& context) {
  DocumentPath path;
  for (const std::string& segment : context) {
    if (segment == "<root>") continue;
    if (segment.size() >= 2 && segment.front() == '[' && segment.back() == ']')
      path.push_back(segment.substr(1, segment.size() - 2));
    else
      path.push_back(segment);
  }
  return path;
}

// The embedded schema, parsed and compiled once per process (validation only reads it).
struct CompiledSchema {
  CompiledSchema() {
    const nlohmann::json schema_json = nlohmann::json::parse(networkSchemaText());
    valijson::SchemaParser parser;
    parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(schema_json), schema);
  }
  valijson::Schema schema;
};

const valijson::Schema& compiledSchema() {
  static const CompiledSchema compiled;
  return compiled.schema;
}

const nlohmann::ordered_json& schemaForMessages() {
  static const nlohmann::ordered_json schema = nlohmann::ordered_json::parse(networkSchemaText());
  return schema;
}

std::vector<RawSchemaError> runValijson(const valijson::Schema& schema, const LocatedDocument& document) {
  const YamlTreeAdapter target({document.root(), &document.index});
  valijson::Validator validator;
  // A valid document (the usual case) is checked without collecting results: valijson then
  // stops at the first error, and only an invalid document is checked again for all of them.
  if (validator.validate(schema, target, nullptr)) return {};
  valijson::ValidationResults results;
  validator.validate(schema, target, &results);

  std::vector<RawSchemaError> errors;
  for (const auto& error : results) errors.push_back({toDocumentPath(error.context), error.description});
  return errors;
}

// valijson's errors as located problems, worded with `schema_for_messages`.
SchemaReport rewriteErrors(const LocatedDocument& document, const nlohmann::ordered_json& schema_for_messages,
                           const std::vector<RawSchemaError>& raw) {
  SchemaReport report;
  if (raw.empty()) return report;
  const SchemaMessages messages(schema_for_messages, document, raw);
  std::set<std::pair<DocumentPath, std::string>> seen;
  for (const RawSchemaError& error : raw) {
    for (SchemaProblem& problem : messages.rewrite(error)) {
      if (!seen.emplace(problem.path, problem.problem.what).second) continue;
      report.error_paths.push_back(problem.path);
      report.problems.push_back(std::move(problem.problem));
    }
  }
  return report;
}

SchemaReport schemaFailure(const std::exception& e, const char* which) {
  SchemaReport report;
  report.problems.push_back(
      {{0, 0}, std::string("internal error: the embedded schema failed: ") + e.what(), "", std::string("a valid ") + which});
  report.error_paths.push_back({});
  return report;
}

}  // namespace

SchemaReport validateAgainstSchema(const LocatedDocument& document) {
  if (document.root() == nullptr) return {};
  std::vector<RawSchemaError> raw;
  try {
    raw = runValijson(compiledSchema(), document);
  } catch (const std::exception& e) {
    return schemaFailure(e, "schemas/network.schema.json");
  }
  return rewriteErrors(document, schemaForMessages(), raw);
}

SchemaReport validateAgainstSchema(const LocatedDocument& document, const nlohmann::ordered_json& schema) {
  if (document.root() == nullptr) return {};
  std::vector<RawSchemaError> raw;
  try {
    const nlohmann::json schema_json = nlohmann::json::parse(schema.dump());
    valijson::Schema compiled;
    valijson::SchemaParser parser;
    parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(schema_json), compiled);
    raw = runValijson(compiled, document);
  } catch (const std::exception& e) {
    return schemaFailure(e, "schema");
  }
  return rewriteErrors(document, schema, raw);
}

}  // namespace cedplan::io::detail
