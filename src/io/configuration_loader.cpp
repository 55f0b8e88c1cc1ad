// The configuration file of `simulate --config` / `run --config` (docs/file-format.md,
// Configuration files; schemas/configuration.schema.json), and the older forms it replaces: a
// `cedplan design` report's `ced` list and a `cedplan run` report's `configuration`.
#include "cedplan/io/configuration_loader.hpp"

#include <cmath>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "cedplan/io/bounded_read.hpp"
#include "io/embedded_schema.hpp"
#include "io/input_limits.hpp"
#include "io/located_document.hpp"
#include "io/schema_validation.hpp"
#include "io/yaml_tree.hpp"

namespace cedplan {

namespace {

using nlohmann::json;
using io::detail::DocumentPath;
using io::detail::LocatedDocument;
using io::detail::PathIndex;

// 1-based line and column of a byte offset.
std::pair<int, int> positionOf(const std::string& text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

std::string idText(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  return {};
}

// "control[1].epsilon" for {"control", "1", "epsilon"}.
std::string keyText(const DocumentPath& path) {
  std::string out;
  for (const std::string& segment : path) {
    const bool index = !segment.empty() && segment.find_first_not_of("0123456789") == std::string::npos;
    out += index ? "[" + segment + "]" : (out.empty() ? "" : ".") + segment;
  }
  return out;
}

// The text as a located document (JSON is YAML's flow style), for positions; nothing when the
// text does not read as YAML, with the reader's problems (e.g. a duplicate key, which JSON
// parsers accept silently).
std::optional<LocatedDocument> locate(const std::string& text, const InputLimits& limits,
                                      std::vector<io::detail::LocatedProblem>& problems) {
  io::detail::YamlTree tree = io::detail::parseYamlTree(text, limits);
  problems = tree.problems;
  if (tree.root == nullptr || !tree.problems.empty()) return std::nullopt;
  return io::detail::locateDocument(std::move(tree));
}

std::vector<Diagnostic> diagnostics(const std::string& file, std::vector<io::detail::LocatedProblem> problems) {
  std::vector<Diagnostic> out;
  for (io::detail::LocatedProblem& p : problems)
    out.push_back({file, p.position.line, p.position.column, std::move(p.what), std::move(p.key), std::move(p.expected)});
  return out;
}

class Reader {
 public:
  Reader(std::string file, const Network& network, const LocatedDocument* located)
      : file_(std::move(file)), network_(network), located_(located) {}

  void fail(const DocumentPath& path, std::string what, std::string expected,
            PathIndex::Anchor anchor = PathIndex::Anchor::Value) {
    io::detail::Position at;
    if (located_ != nullptr) at = located_->index.position(path, anchor);
    problems_.push_back({file_, at.line, at.column, std::move(what), keyText(path), std::move(expected)});
  }

  std::optional<double> number(const json& entry, const DocumentPath& path, const char* key) {
    DocumentPath at = path;
    at.emplace_back(key);
    if (!entry.contains(key) || !entry[key].is_number()) {
      fail(entry.contains(key) ? at : path, std::string("missing or not a number: ") + key, "a finite number",
           entry.contains(key) ? PathIndex::Anchor::Value : PathIndex::Anchor::Element);
      return std::nullopt;
    }
    const double x = entry[key].get<double>();
    if (!std::isfinite(x)) {
      fail(at, "not a finite number", "a finite number");
      return std::nullopt;
    }
    return x;
  }

  std::optional<BusIndex> bus(const json& entry, const DocumentPath& path) {
    DocumentPath at = path;
    at.emplace_back("bus");
    const json value = entry.value("bus", json());
    const auto found = network_.findBus(idText(value));
    if (!found) {
      fail(at, "unknown bus " + value.dump(), "a bus id of " + network_.name());
      return std::nullopt;
    }
    if (network_.bus(*found).kind != BusKind::Inverter) {
      fail(at, "bus " + network_.bus(*found).id + " is a " + toString(network_.bus(*found).kind) + " bus",
           "an inverter bus (only an inverter runs droop or CED)");
      return std::nullopt;
    }
    if (!listed_.insert(found->value()).second) {
      fail(at, "bus " + network_.bus(*found).id + " is listed twice", "one entry per inverter");
      return std::nullopt;
    }
    return found;
  }

  std::optional<LineIndex> incidentLine(const json& entry, const DocumentPath& path, BusIndex at_bus) {
    DocumentPath at = path;
    at.emplace_back("line");
    const json value = entry.value("line", json());
    const auto found = network_.findLine(idText(value));
    if (!found) {
      fail(entry.contains("line") ? at : path, "unknown line " + value.dump(), "a line id of " + network_.name(),
           entry.contains("line") ? PathIndex::Anchor::Value : PathIndex::Anchor::Element);
      return std::nullopt;
    }
    const Line& line = network_.line(*found);
    if (line.from != at_bus && line.to != at_bus) {
      fail(at, "line " + line.id + " is not incident to bus " + network_.bus(at_bus).id,
           "a line with an end at bus " + network_.bus(at_bus).id);
      return std::nullopt;
    }
    return found;
  }

  // One entry of the `control` list (the schema has checked its shape when hand-written).
  void controlEntry(const json& e, const DocumentPath& path, ControlConfiguration& control) {
    if (!e.is_object()) {
      fail(path, "not an object", "{bus, law, ...}", PathIndex::Anchor::Element);
      return;
    }
    const std::string law_text = e.value("law", "");
    const auto b = bus(e, path);
    if (law_text == "droop") return;  // plain droop: as if not listed
    const std::optional<CedLaw> law = parseEnum<CedLaw>(law_text);
    if (!law) {
      DocumentPath at = path;
      at.emplace_back("law");
      fail(at, "unknown law " + e.value("law", json()).dump(), "one of single_line, all_incident, droop");
      return;
    }
    const auto epsilon = number(e, path, "epsilon");
    if (epsilon && !(*epsilon > 0.0 && *epsilon < 1.0)) {
      DocumentPath at = path;
      at.emplace_back("epsilon");
      fail(at, "epsilon = " + std::to_string(*epsilon), "0 < epsilon < 1");
    }
    if (*law == CedLaw::SingleLine) {
      const auto line = b ? incidentLine(e, path, *b) : std::nullopt;
      const auto gamma = number(e, path, "gamma_max");
      if (gamma && !(*gamma >= 1.0)) {
        DocumentPath at = path;
        at.emplace_back("gamma_max");
        fail(at, "gamma_max = " + std::to_string(*gamma), "gamma_max >= 1");
      }
      if (b && line && gamma && epsilon) control.ced.push_back({*b, *line, *gamma, *epsilon, CedLaw::SingleLine});
      return;
    }
    const auto c = number(e, path, "C");
    if (c && !(*c > 0.0)) {
      DocumentPath at = path;
      at.emplace_back("C");
      fail(at, "C = " + std::to_string(*c), "C > 0");
    }
    if (b && network_.incident(*b).empty()) {
      fail(path, "bus " + network_.bus(*b).id + " has no line", "an inverter with incident lines",
           PathIndex::Anchor::Element);
      return;
    }
    if (b && epsilon && c)
      control.ced.push_back({*b, network_.incident(*b).front().line, 1.0, *epsilon, CedLaw::AllIncident, *c});
  }

  // The older entry form {bus, line, gamma_max, epsilon} (design report `ced`, run report
  // `configuration`); an entry with `law` is read as a `control` entry.
  void legacyEntry(const json& e, const DocumentPath& path, ControlConfiguration& control) {
    if (e.is_object() && e.contains("law")) {
      controlEntry(e, path, control);
      return;
    }
    if (!e.is_object()) {
      fail(path, "not an object", "{bus, line, gamma_max, epsilon}", PathIndex::Anchor::Element);
      return;
    }
    const auto b = bus(e, path);
    const auto line = b ? incidentLine(e, path, *b) : std::nullopt;
    const auto gamma = number(e, path, "gamma_max");
    const auto epsilon = number(e, path, "epsilon");
    if (b && line && gamma && epsilon) control.ced.push_back({*b, *line, *gamma, *epsilon});
  }

  ControlConfiguration read(const json& doc) {
    ControlConfiguration control;
    if (!doc.is_object()) {
      fail({}, "not a JSON object", "a configuration {\"control\": [...]} or the output of `cedplan design`",
           PathIndex::Anchor::Element);
      return control;
    }
    if (!doc.contains("command")) return readList(doc, "control", false);
    const std::string command = doc.value("command", "");
    if (command == "design") {
      if (doc.value("valid", false) != true)
        fail({"valid"}, "the configuration is not valid" + (doc.contains("reason") ? ": " + doc["reason"].dump() : ""),
             "a configuration whose checks all pass");
      return doc.contains("control") ? readList(doc, "control", false) : readList(doc, "ced", true);
    }
    if (command == "run") return readList(doc, "configuration", true);
    fail({"command"}, "not a cedplan configuration",
         "a configuration {\"control\": [...]}, or the output of `cedplan design` (command: design) or `cedplan run`");
    return control;
  }

  std::vector<Diagnostic>& problems() { return problems_; }

 private:
  ControlConfiguration readList(const json& doc, const char* key, bool legacy) {
    ControlConfiguration control;
    if (!doc.contains(key) || !doc[key].is_array()) {
      fail(doc.contains(key) ? DocumentPath{key} : DocumentPath{}, std::string("missing or not an array: ") + key,
           "a list of CED inverters", PathIndex::Anchor::Element);
      return control;
    }
    const json& entries = doc[key];
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const DocumentPath path{key, std::to_string(i)};
      if (legacy)
        legacyEntry(entries[i], path, control);
      else
        controlEntry(entries[i], path, control);
    }
    if (problems_.empty())
      for (const std::string& p : controlProblems(network_, control))
        fail({key}, p, "a configuration for this network", PathIndex::Anchor::Element);
    return control;
  }

  std::string file_;
  const Network& network_;
  const LocatedDocument* located_;
  std::set<std::size_t> listed_;
  std::vector<Diagnostic> problems_;
};

std::vector<Diagnostic> schemaProblems(const std::string& file, const LocatedDocument& document) {
  const nlohmann::ordered_json schema = nlohmann::ordered_json::parse(io::detail::configurationSchemaText());
  return diagnostics(file, io::detail::validateAgainstSchema(document, schema).problems);
}

}  // namespace

ConfigurationLoad readConfigurationFile(const std::filesystem::path& path, const Network& network,
                                        const InputLimits& limits) {
  const std::string file = path.string();
  const BoundedRead read = readFileBounded(path, limits.max_bytes);
  if (!read.text) return {std::vector<Diagnostic>{{file, 0, 0, read.problem, "", "a readable JSON file"}}};
  const std::string& text = *read.text;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    const auto [line, column] = positionOf(text, e.byte == 0 ? 0 : e.byte - 1);
    return {std::vector<Diagnostic>{{file, line, column, "invalid JSON", "", e.what()}}};
  } catch (const json::out_of_range& e) {  // 406: a number that overflows a double, e.g. 1e400
    return {std::vector<Diagnostic>{{file, 0, 0, "invalid JSON: a number out of the range of a double", "",
                                     std::string("a finite number (") + e.what() + ")"}}};
  }
  // A run report (large, machine-written) is read by key path only; any other document is
  // located too, and a hand-written configuration is checked against its schema first.
  const bool report = doc.is_object() && doc.contains("command");
  std::optional<LocatedDocument> located;
  std::vector<io::detail::LocatedProblem> reading;
  if (!(report && doc.value("command", "") == "run")) located = locate(text, limits, reading);
  if (!report) {  // hand-written: it must read as a document and pass the schema
    if (!located) {
      if (reading.empty()) reading.push_back({{0, 0}, "cannot be checked against the schema", "", "a JSON object"});
      return {diagnostics(file, std::move(reading))};
    }
    std::vector<Diagnostic> problems = schemaProblems(file, *located);
    if (!problems.empty()) return {std::move(problems)};
  }
  Reader reader(file, network, located ? &*located : nullptr);
  ControlConfiguration control = reader.read(doc);
  if (!reader.problems().empty()) return {std::move(reader.problems())};
  return {std::move(control)};
}

ControlConfiguration loadConfiguration(const std::filesystem::path& path, const Network& network,
                                       const InputLimits& limits) {
  ConfigurationLoad load = readConfigurationFile(path, network, limits);
  if (!load.ok()) throw InputError(std::get<std::vector<Diagnostic>>(load.value));
  return std::get<ControlConfiguration>(load.value);
}

}  // namespace cedplan
