#include "support/json_schema.hpp"

#include <fstream>
#include <stdexcept>

#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace cedplan::testing {

namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(in);
}

std::string schemaPath(const std::string& uri) {
  const std::size_t slash = uri.find_last_of('/');
  return sourcePath("schemas/" + (slash == std::string::npos ? uri : uri.substr(slash + 1)));
}

}  // namespace

std::string sourcePath(const std::string& relative) { return std::string(CEDPLAN_SOURCE_DIR) + "/" + relative; }

std::vector<std::string> schemaViolations(const nlohmann::json& document, const std::string& schema_file) {
  const nlohmann::json schema_doc = readJson(sourcePath("schemas/" + schema_file));
  valijson::Schema schema;
  valijson::SchemaParser parser;
  const auto fetch = [](const std::string& uri) -> const nlohmann::json* {
    return new nlohmann::json(readJson(schemaPath(uri)));
  };
  const auto free_doc = [](const nlohmann::json* doc) { delete doc; };
  parser.populateSchema(valijson::adapters::NlohmannJsonAdapter(schema_doc), schema, fetch, free_doc);

  valijson::Validator validator;
  valijson::ValidationResults results;
  std::vector<std::string> violations;
  if (!validator.validate(schema, valijson::adapters::NlohmannJsonAdapter(document), &results)) {
    valijson::ValidationResults::Error error;
    while (results.popError(error)) {
      std::string path;
      for (const std::string& part : error.context) path += part;
      violations.push_back(path + ": " + error.description);
    }
  }
  return violations;
}

}  // namespace cedplan::testing
