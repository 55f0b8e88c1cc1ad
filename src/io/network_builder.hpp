#pragma once
// Builds the Network from the (schema-checked) document, resolving bus references.
// Lenient: it also runs on documents with schema errors, skipping what it cannot use, so that
// semantic checks can still run on the intact elements.
#include <optional>
#include <vector>

#include "cedplan/model/network.hpp"
#include "io/located_document.hpp"
#include "io/source_position.hpp"

namespace cedplan::io::detail {

struct BuiltNetwork {
  std::optional<Network> network;            // absent when the top level is unusable
  std::vector<std::size_t> bus_source;       // bus index -> position in the file's `buses`
  std::vector<std::size_t> line_source;      // line index -> position in `lines`
  std::vector<std::size_t> scenario_source;  // scenario index -> position in `scenarios`
  bool complete = true;                      // every bus and line of the file is in `network`
  std::vector<LocatedProblem> problems;      // dangling references
  std::vector<DocumentPath> problem_paths;
};

[[nodiscard]] BuiltNetwork buildNetwork(const LocatedDocument& document);

}  // namespace cedplan::io::detail
