#include "io/model_problem_location.hpp"

#include <string>

namespace cedplan::io::detail {

namespace {

std::optional<DocumentPath> elementPath(const ElementRef& element, const BuiltNetwork& built) {
  const auto at = [&](const char* list, const std::vector<std::size_t>& source) -> std::optional<DocumentPath> {
    if (element.index >= source.size()) return std::nullopt;
    return DocumentPath{list, std::to_string(source[element.index])};
  };
  switch (element.kind) {
    case ElementRef::Kind::Network: return DocumentPath{};
    case ElementRef::Kind::Bus: return at("buses", built.bus_source);
    case ElementRef::Kind::Line: return at("lines", built.line_source);
    case ElementRef::Kind::Scenario: return at("scenarios", built.scenario_source);
  }
  return std::nullopt;
}

bool hasErrorAt(const DocumentPath& element, const std::vector<DocumentPath>& error_paths) {
  for (const DocumentPath& error : error_paths) {
    if (startsWith(error, element)) return true;                    // inside the element
    if (!error.empty() && startsWith(element, error)) return true;  // at an enclosing list
  }
  return false;
}

// A semantic check on an element is only meaningful if the element was read without error
// (for a line: its end buses too, whose voltages enter its capacity; for a scenario input: the
// bus whose range it is checked against, ModelProblem::bus); network-wide checks (connectivity)
// need every bus and line.
bool isSuppressed(const ModelProblem& problem, const DocumentPath& element, const DocumentPath& full,
                  const Network& network, const BuiltNetwork& built, const std::vector<DocumentPath>& error_paths) {
  if (element.empty()) {
    if (!built.complete) return true;
    for (const DocumentPath& error : error_paths)
      if (!error.empty() && startsWith(full, error)) return true;
    return false;
  }
  if (hasErrorAt(element, error_paths)) return true;
  if (problem.bus && problem.bus->value() < built.bus_source.size() &&
      hasErrorAt({"buses", std::to_string(built.bus_source[problem.bus->value()])}, error_paths))
    return true;
  if (problem.element.kind == ElementRef::Kind::Line && problem.element.index < network.numLines()) {
    const Line& line = network.lines()[problem.element.index];
    for (const BusIndex end : {line.from, line.to}) {
      if (end.value() >= built.bus_source.size()) continue;
      if (hasErrorAt({"buses", std::to_string(built.bus_source[end.value()])}, error_paths)) return true;
    }
  }
  return false;
}

}  // namespace

DocumentPath splitKeyPath(const std::string& key) {
  DocumentPath path;
  std::string current;
  const auto flush = [&] {
    if (!current.empty()) path.push_back(current);
    current.clear();
  };
  for (const char c : key) {
    if (c == '.' || c == '[') {
      flush();
    } else if (c == ']') {
      flush();
    } else {
      current += c;
    }
  }
  flush();
  return path;
}

std::optional<LocatedProblem> locateModelProblem(const ModelProblem& problem, const BuiltNetwork& built,
                                                 const PathIndex& index, const std::vector<DocumentPath>& error_paths) {
  const std::optional<DocumentPath> element = elementPath(problem.element, built);
  if (!element) return std::nullopt;
  DocumentPath path = *element;
  for (std::string& segment : splitKeyPath(problem.key)) path.push_back(std::move(segment));
  if (isSuppressed(problem, *element, path, *built.network, built, error_paths)) return std::nullopt;
  return LocatedProblem{index.position(path, PathIndex::Anchor::Value), problem.what, index.keyText(path),
                        problem.expected};
}

}  // namespace cedplan::io::detail
