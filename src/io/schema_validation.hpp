#pragma once
// Validation of the document against the embedded JSON Schema (valijson), with each error
// rewritten into a located, specific message.
#include <vector>

#include "io/document_json.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

struct SchemaReport {
  std::vector<LocatedProblem> problems;
  std::vector<DocumentPath> error_paths;  // the offending key of each problem
};

[[nodiscard]] SchemaReport validateAgainstSchema(const JsonDocument& document);

}  // namespace cedplan::io::detail
