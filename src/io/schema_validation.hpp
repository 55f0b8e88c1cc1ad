#pragma once
// Validation of the document against the embedded JSON Schema (valijson), with each error
// rewritten into a located, specific message.
#include <vector>

#include <nlohmann/json.hpp>

#include "io/located_document.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

struct SchemaReport {
  std::vector<LocatedProblem> problems;
  std::vector<DocumentPath> error_paths;  // the offending key of each problem
};

// Against the embedded network schema (compiled once per process).
[[nodiscard]] SchemaReport validateAgainstSchema(const LocatedDocument& document);

// Against `schema` (compiled for this call: small schemas, e.g. the configuration file's).
[[nodiscard]] SchemaReport validateAgainstSchema(const LocatedDocument& document, const nlohmann::ordered_json& schema);

}  // namespace cedplan::io::detail
