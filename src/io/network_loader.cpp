#include "cedplan/io/network_loader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include "cedplan/model/validation.hpp"
#include "io/located_document.hpp"
#include "io/input_limits.hpp"
#include "io/model_problem_location.hpp"
#include "io/network_builder.hpp"
#include "io/schema_validation.hpp"
#include "io/text_checks.hpp"
#include "io/yaml_tree.hpp"

namespace cedplan {

namespace {

using io::detail::DocumentPath;
using io::detail::LocatedProblem;

// What the stages found: the network (when no error), every error, and the problems accepted
// as warnings.
struct StagesOutcome {
  std::optional<Network> network;
  std::vector<LocatedProblem> errors;
  std::vector<LocatedProblem> warnings;
};

// The hint a scenario range problem carries, by how it is treated.
std::string rangeHint(OutsideRange outside_range) {
  return outside_range == OutsideRange::Allow
             ? "; run anyway (--allow-outside-range): the scenario is marked outside_range in the reports"
             : "; --allow-outside-range runs the scenario anyway, marked outside_range";
}

// The stages of parseNetwork, each adding its problems; semantic checks run on the elements
// the earlier stages left intact.
StagesOutcome runStages(std::string_view text, const InputLimits& limits, OutsideRange outside_range) {
  StagesOutcome outcome;
  std::vector<LocatedProblem>& problems = outcome.errors;
  if (auto problem = io::detail::checkText(text, limits.max_bytes)) {
    problems.push_back(std::move(*problem));
    return outcome;
  }

  io::detail::YamlTree tree = io::detail::parseYamlTree(text, limits);
  problems = std::move(tree.problems);
  if (tree.root == nullptr) return outcome;

  const io::detail::LocatedDocument document = io::detail::locateDocument(std::move(tree));
  std::vector<DocumentPath> error_paths = document.non_finite_paths;
  problems.insert(problems.end(), document.problems.begin(), document.problems.end());

  io::detail::SchemaReport schema = io::detail::validateAgainstSchema(document);
  problems.insert(problems.end(), schema.problems.begin(), schema.problems.end());
  error_paths.insert(error_paths.end(), schema.error_paths.begin(), schema.error_paths.end());

  io::detail::BuiltNetwork built = io::detail::buildNetwork(document);
  problems.insert(problems.end(), built.problems.begin(), built.problems.end());
  error_paths.insert(error_paths.end(), built.problem_paths.begin(), built.problem_paths.end());

  if (built.network) {
    for (const ModelProblem& problem : checkNetwork(*built.network)) {
      if (auto located = io::detail::locateModelProblem(problem, built, document.index, error_paths))
        problems.push_back(std::move(*located));
    }
    std::vector<LocatedProblem>& range_problems =
        outside_range == OutsideRange::Allow ? outcome.warnings : problems;
    for (ModelProblem& problem : checkScenarioRanges(*built.network)) {
      problem.expected += rangeHint(outside_range);
      if (auto located = io::detail::locateModelProblem(problem, built, document.index, error_paths))
        range_problems.push_back(std::move(*located));
    }
  }
  if (problems.empty() && built.network) {
    outcome.network = std::move(*built.network);
    return outcome;
  }
  if (problems.empty())
    problems.push_back({{1, 1}, "the file does not describe a network", "", "the format of SPEC §10"});
  return outcome;
}

std::vector<Diagnostic> toDiagnostics(std::vector<LocatedProblem> problems, const std::string& file,
                                      Diagnostic::Severity severity = Diagnostic::Severity::Error) {
  std::stable_sort(problems.begin(), problems.end(), [](const LocatedProblem& a, const LocatedProblem& b) {
    return std::pair(a.position.line, a.position.column) < std::pair(b.position.line, b.position.column);
  });
  std::vector<Diagnostic> diagnostics;
  const std::size_t shown = std::min(problems.size(), io::detail::kMaxDiagnostics);
  diagnostics.reserve(shown + 1);
  for (std::size_t i = 0; i < shown; ++i) {
    LocatedProblem& p = problems[i];
    diagnostics.push_back({file, p.position.line, p.position.column, std::move(p.what), std::move(p.key),
                           std::move(p.expected), severity});
  }
  if (shown < problems.size()) {
    const LocatedProblem& next = problems[shown];
    const bool warnings = severity == Diagnostic::Severity::Warning;
    diagnostics.push_back({file, next.position.line, next.position.column,
                           std::to_string(problems.size() - shown) +
                               (warnings ? " more warnings" : " more problems") + " not shown",
                           "",
                           "a file with fewer " + std::string(warnings ? "warnings" : "errors") +
                               " (the first " + std::to_string(shown) + " are listed)",
                           severity});
  }
  return diagnostics;
}

LoadResult failure(const std::string& file, std::string what, std::string expected) {
  return {std::vector<Diagnostic>{{file, 0, 0, std::move(what), "", std::move(expected)}}, {}};
}

}  // namespace

LoadResult parseNetwork(std::string_view yaml_text, const std::string& display_name,
                        const InputLimits& limits, OutsideRange outside_range) {
  try {
    StagesOutcome outcome = runStages(yaml_text, limits, outside_range);
    std::vector<Diagnostic> warnings =
        toDiagnostics(std::move(outcome.warnings), display_name, Diagnostic::Severity::Warning);
    if (outcome.network) return {std::move(*outcome.network), std::move(warnings)};
    return {toDiagnostics(std::move(outcome.errors), display_name), std::move(warnings)};
  } catch (const std::bad_alloc&) {
    return failure(display_name, "out of memory while reading the file", "a smaller input");
  } catch (const std::exception& e) {
    return failure(display_name, std::string("internal error while reading the file: ") + e.what(),
                   "a readable network file (please report this)");
  } catch (...) {
    return failure(display_name, "internal error while reading the file", "a readable network file (please report this)");
  }
}

LoadResult readNetworkFile(const std::filesystem::path& path, const InputLimits& limits,
                           OutsideRange outside_range) {
  const std::string file = path.string();
  try {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) return failure(file, "cannot open the file: no such file", "a readable file");
    if (std::filesystem::is_directory(status)) return failure(file, "cannot read the file: it is a directory", "a network file");
    std::size_t expected_size = 0;
    if (std::filesystem::is_regular_file(status)) {
      const auto size = std::filesystem::file_size(path, ec);
      if (!ec && size > limits.max_bytes) {
        io::detail::LocatedProblem problem = io::detail::fileTooLarge(size, limits.max_bytes);
        return failure(file, std::move(problem.what), std::move(problem.expected));
      }
      if (!ec) expected_size = static_cast<std::size_t>(size);
    }
    std::ifstream input(path, std::ios::binary);
    if (!input) return failure(file, std::string("cannot open the file: ") + std::strerror(errno), "a readable file");
    std::string text;
    text.reserve(expected_size + 1);  // a regular file is read without growing the string
    // Read at most one byte past the limit, so that a pipe or device cannot exhaust memory.
    std::vector<char> buffer(1 << 16);
    while (input && text.size() <= limits.max_bytes) {
      input.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      text.append(buffer.data(), static_cast<std::size_t>(input.gcount()));
    }
    if (input.bad()) return failure(file, "cannot read the file: I/O error", "a readable file");
    if (text.size() > limits.max_bytes) {  // a pipe or device: the size was not known before
      io::detail::LocatedProblem problem = io::detail::fileTooLarge(text.size(), limits.max_bytes);
      return failure(file, "file too large (more than " + std::to_string(limits.max_bytes) + " bytes)",
                     std::move(problem.expected));
    }
    return parseNetwork(text, file, limits, outside_range);
  } catch (const std::exception& e) {
    return failure(file, std::string("cannot read the file: ") + e.what(), "a readable file");
  }
}

Network loadNetwork(const std::filesystem::path& path, const InputLimits& limits) {
  LoadResult result = readNetworkFile(path, limits);
  if (!result.ok()) throw InputError(std::get<std::vector<Diagnostic>>(std::move(result.value)));
  return std::get<Network>(std::move(result.value));
}

}  // namespace cedplan
