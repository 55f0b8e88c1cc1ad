#include "cedplan/io/configuration_loader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cedplan/io/bounded_read.hpp"
#include "io/input_limits.hpp"

namespace cedplan {

namespace {

using nlohmann::json;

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

class Reader {
 public:
  Reader(std::string file, const Network& network) : file_(std::move(file)), network_(network) {}

  void fail(const std::string& key, std::string what, std::string expected) {
    problems_.push_back({file_, 0, 0, std::move(what), key, std::move(expected)});
  }

  std::optional<double> number(const json& entry, const std::string& path, const char* key) {
    if (!entry.contains(key) || !entry[key].is_number()) {
      fail(path + "." + key, "missing or not a number", "a finite number");
      return std::nullopt;
    }
    const double x = entry[key].get<double>();
    if (!std::isfinite(x)) {
      fail(path + "." + key, "not a finite number", "a finite number");
      return std::nullopt;
    }
    return x;
  }

  ControlConfiguration read(const json& doc) {
    ControlConfiguration control;
    if (!doc.is_object()) {
      fail("", "not a JSON object", "the output of `cedplan design` or `cedplan run`");
      return control;
    }
    const std::string command = doc.value("command", "");
    const json* entries = nullptr;
    if (command == "design") {
      if (doc.value("valid", false) != true)
        fail("valid", "the configuration is not valid" + (doc.contains("reason") ? ": " + doc["reason"].dump() : ""),
             "a configuration whose checks all pass");
      if (doc.contains("ced")) entries = &doc["ced"];
    } else if (command == "run") {
      if (doc.contains("configuration")) entries = &doc["configuration"];
    } else {
      fail("command", "not a cedplan configuration", "the output of `cedplan design` (command: design) or `cedplan run`");
      return control;
    }
    if (entries == nullptr || !entries->is_array()) {
      fail(command == "design" ? "ced" : "configuration", "missing or not an array", "a list of CED inverters");
      return control;
    }
    for (std::size_t i = 0; i < entries->size(); ++i) {
      const json& e = (*entries)[i];
      const std::string path = (command == "design" ? "ced[" : "configuration[") + std::to_string(i) + "]";
      const auto bus = network_.findBus(idText(e.value("bus", json())));
      const auto line = network_.findLine(idText(e.value("line", json())));
      if (!bus) fail(path + ".bus", "unknown bus " + e.value("bus", json()).dump(), "a bus id of " + network_.name());
      if (!line) fail(path + ".line", "unknown line " + e.value("line", json()).dump(), "a line id of " + network_.name());
      const auto gamma = number(e, path, "gamma_max");
      const auto epsilon = number(e, path, "epsilon");
      if (bus && line && gamma && epsilon) control.ced.push_back({*bus, *line, *gamma, *epsilon});
    }
    if (problems_.empty())
      for (const std::string& p : controlProblems(network_, control))
        fail(command == "design" ? "ced" : "configuration", p, "a configuration designed for this network");
    return control;
  }

  std::vector<Diagnostic>& problems() { return problems_; }

 private:
  std::string file_;
  const Network& network_;
  std::vector<Diagnostic> problems_;
};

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
  Reader reader(file, network);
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
