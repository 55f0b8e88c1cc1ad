#include "cedplan/io/network_yaml_writer.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "cedplan/model/printable_text.hpp"
#include "io/text_checks.hpp"

namespace cedplan::io {

namespace {

constexpr std::size_t kMaxPlainIdDigits = 9;  // longer digit strings are quoted (no integer overflow on reading)

std::string number(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, ec == std::errc() ? end : buffer);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";  // a float, also to the eye
  return text;
}

// A double-quoted YAML scalar (JSON escapes are valid YAML escapes): control characters and
// bidirectional overrides are written as \uXXXX, never raw (model/printable_text.hpp; the
// loader then refuses them with their position, so an imported name cannot forge output).
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return escapeUnprintable(out) + '"';
}

// Decimal integers without leading zeros read back as the same id text; anything else is quoted.
std::string idText(const std::string& id) {
  const bool plain = !id.empty() && id.size() <= kMaxPlainIdDigits && (id == "0" || id[0] != '0') &&
                     id.find_first_not_of("0123456789") == std::string::npos;
  return plain ? id : quoted(id);
}

// Comment text on one line, valid UTF-8 (the loader refuses anything else): control
// characters become spaces, bytes of ill-formed sequences U+FFFD.
std::string commentText(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = detail::utf8SequenceLength(text, i);
    if (length == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out += isUnprintable(utf8CodePoint(text, i, length)) ? std::string(1, ' ') : text.substr(i, length);
      i += length;
    }
  }
  return out;
}

void endLine(std::string& out, const std::vector<std::string>& comments, std::size_t i) {
  if (i < comments.size() && !comments[i].empty()) out += "  # " + commentText(comments[i]);
  out += '\n';
}

std::string busEntry(const Bus& bus) {
  std::string s = "{id: " + idText(bus.id) + ", kind: " + toString(bus.kind);
  if (bus.voltage != 1.0) s += ", V: " + number(bus.voltage);
  switch (bus.kind) {
    case BusKind::Inverter:
      s += ", R: " + number(bus.droop_gain) + ", D_load: " + number(bus.load_damping);
      s += ", pg_min: " + number(bus.pg_min) + ", pg_max: " + number(bus.pg_max);
      break;
    case BusKind::Network:
      s += ", D_load: " + number(bus.load_damping);
      s += ", pg_min: " + number(bus.pg_min) + ", pg_max: " + number(bus.pg_max);
      break;
    case BusKind::Infinite:
      break;
  }
  return s + ", pl_max: " + number(bus.pl_max) + "}";
}

std::string lineEntry(const Network& network, const Line& line) {
  const std::string& from = network.bus(line.from).id;
  const std::string& to = network.bus(line.to).id;
  std::string s = "{";
  if (line.id != from + "-" + to) s += "id: " + idText(line.id) + ", ";
  s += "from: " + idText(from) + ", to: " + idText(to) + ", B: " + number(line.susceptance) +
       ", pmax: " + number(line.pmax);
  if (line.conductance != 0.0) s += ", G: " + number(line.conductance);
  if (line.limit_at != LimitAt::Both) s += std::string(", limit_at: ") + toString(line.limit_at);
  return s + "}";
}

std::string valueMap(const Network& network, const std::vector<std::pair<BusIndex, double>>& values) {
  std::string s = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    s += (i ? ", " : "") + idText(network.bus(values[i].first).id) + ": " + number(values[i].second);
  }
  return s + "}";
}

void writeScenario(std::string& out, const Network& network, const Scenario& scenario) {
  out += "  - name: " + quoted(scenario.name) + "\n";
  out += "    duration: " + number(scenario.duration) + "\n";
  const InputChange& initial = scenario.initial;
  if (!initial.pref.empty() || !initial.pload.empty() || scenario.state) {
    out += "    initial:\n";
    if (!initial.pref.empty()) out += "      pref: " + valueMap(network, initial.pref) + "\n";
    if (!initial.pload.empty()) out += "      pload: " + valueMap(network, initial.pload) + "\n";
    if (scenario.state) {
      out += "      state:\n        angles: " + valueMap(network, scenario.state->angles) + "\n";
      if (!scenario.state->frequencies.empty())
        out += "        frequencies: " + valueMap(network, scenario.state->frequencies) + "\n";
    }
  }
  if (scenario.steps.empty()) return;
  out += "    steps:\n";
  for (const ScenarioStep& step : scenario.steps) {
    out += "      - {at: " + number(step.at);
    if (!step.change.pref.empty()) out += ", pref: " + valueMap(network, step.change.pref);
    if (!step.change.pload.empty()) out += ", pload: " + valueMap(network, step.change.pload);
    out += "}\n";
  }
}

}  // namespace

std::string writeNetworkYaml(const Network& network, const NetworkYamlAnnotations& annotations) {
  std::string out;
  out.reserve(128 * (network.numBuses() + network.numLines()) + 4096);
  for (const std::string& line : annotations.header) out += (line.empty() ? "#" : "# " + commentText(line)) + "\n";
  out += "cedplan: 1\n";
  out += "name: " + quoted(network.name()) + "\n";
  out += "buses:\n";
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    out += "  - " + busEntry(network.buses()[b]);
    endLine(out, annotations.bus_comments, b);
  }
  out += network.lines().empty() ? "lines: []\n" : "lines:\n";
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    out += "  - " + lineEntry(network, network.lines()[l]);
    endLine(out, annotations.line_comments, l);
  }
  if (!network.scenarios().empty()) {
    out += "scenarios:\n";
    for (const Scenario& s : network.scenarios()) writeScenario(out, network, s);
  }
  return out;
}

}  // namespace cedplan::io
