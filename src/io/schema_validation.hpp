#pragma once
// Validation of the document against the embedded JSON Schema (valijson), with each error
// rewritten into a located, specific message.
#include <vector>

#include "io/located_document.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

struct SchemaReport {
  std::vector<LocatedProblem> problems;
  std::vector<DocumentPath> error_paths;  // the offending key of each problem
};

[[nodiscard]] SchemaReport validateAgainstSchema(const LocatedDocument& document);

}  // namespace cedplan::io::detail
