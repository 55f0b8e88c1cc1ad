#pragma once
// Maps a semantic problem of checkNetwork() back to the file: element + key -> document path
// -> position; drops problems on elements that already have a schema or reference error.
#include <optional>
#include <vector>

#include "cedplan/model/validation.hpp"
#include "io/located_document.hpp"
#include "io/network_builder.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

// "steps[1].at" -> {"steps", "1", "at"}
[[nodiscard]] DocumentPath splitKeyPath(const std::string& key);

[[nodiscard]] std::optional<LocatedProblem> locateModelProblem(const ModelProblem& problem, const BuiltNetwork& built,
                                                               const PathIndex& index,
                                                               const std::vector<DocumentPath>& error_paths);

}  // namespace cedplan::io::detail
