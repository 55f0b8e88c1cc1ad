#include "cli_support.hpp"

#include <charconv>
#include <cmath>
#include <iostream>

#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/json_report.hpp"

namespace cedplan::cli {

namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) items.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

std::string knownLineIds(const Network& network) {
  std::string ids;
  for (const Line& l : network.lines()) {
    if (ids.size() > 200) return ids + ", ...";
    ids += (ids.empty() ? "" : ", ") + l.id;
  }
  return ids;
}

}  // namespace

KeyLineSet parseKeySet(const Network& network, const std::string& text) {
  KeyLineSet key(network.numLines());
  for (const std::string& id : splitList(text)) {
    const auto line = network.findLine(id);
    if (!line) throw UsageError("--key: no line with id '" + id + "' (lines: " + knownLineIds(network) + ")");
    key.insert(*line);
  }
  return key;
}

void parseBusValues(const Network& network, const std::string& option, const std::string& text,
                    std::vector<double>& values) {
  for (const std::string& item : splitList(text)) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw UsageError(option + ": '" + item + "' is not of the form BUS=VALUE");
    const std::string id = item.substr(0, eq);
    const std::string number = item.substr(eq + 1);
    const auto bus = network.findBus(id);
    if (!bus) throw UsageError(option + ": no bus with id '" + id + "'");
    double value = 0.0;
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (ec != std::errc() || end != number.data() + number.size() || !std::isfinite(value))
      throw UsageError(option + ": '" + number + "' (bus " + id + ") is not a finite number");
    values[bus->value()] = value;
  }
}

Network loadNetworkOrThrow(const std::string& path) { return loadNetwork(path); }

void emit(const nlohmann::ordered_json& document, const std::optional<std::string>& output) {
  const std::string text = toJsonText(document);
  if (output) {
    writeFileAtomically(*output, text);
  } else {
    std::cout << text;
    std::cout.flush();
  }
}

}  // namespace cedplan::cli
