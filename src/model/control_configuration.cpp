#include "cedplan/model/control_configuration.hpp"

#include <cmath>
#include <set>

namespace cedplan {

std::vector<LineIndex> enforcedLines(const Network& network, const CedControl& ced) {
  if (ced.law == CedLaw::SingleLine) return {ced.line};
  std::vector<LineIndex> lines;
  for (const Incidence& inc : network.incident(ced.bus)) lines.push_back(inc.line);
  return lines;
}

std::vector<std::string> controlProblems(const Network& network, const ControlConfiguration& control) {
  std::vector<std::string> problems;
  std::set<std::size_t> seen;
  for (std::size_t i = 0; i < control.ced.size(); ++i) {
    const CedControl& ced = control.ced[i];
    const std::string where = "ced[" + std::to_string(i) + "]";
    const bool single = ced.law == CedLaw::SingleLine;
    const bool bus_ok = ced.bus.value() < network.numBuses();
    const bool line_ok = ced.line.value() < network.numLines();
    if (!bus_ok) problems.push_back(where + ".bus = " + std::to_string(ced.bus.value()) +
                                    ". Violated constraint: bus index < " +
                                    std::to_string(network.numBuses()));
    if (!line_ok) problems.push_back(where + ".line = " + std::to_string(ced.line.value()) +
                                     ". Violated constraint: line index < " +
                                     std::to_string(network.numLines()));
    if (bus_ok && network.bus(ced.bus).kind != BusKind::Inverter)
      problems.push_back(where + ".bus = " + network.bus(ced.bus).id +
                         ". Violated constraint: a CED bus is an inverter");
    if (bus_ok && line_ok && network.line(ced.line).from != ced.bus && network.line(ced.line).to != ced.bus)
      problems.push_back(where + ".line = " + network.line(ced.line).id +
                         ". Violated constraint: the line is incident to bus " + network.bus(ced.bus).id);
    if (bus_ok && !seen.insert(ced.bus.value()).second)
      problems.push_back(where + ".bus = " + network.bus(ced.bus).id +
                         ". Violated constraint: one control law per CED inverter (the bus is listed once)");
    if (single && (!(ced.gamma_max >= 1.0) || !std::isfinite(ced.gamma_max)))
      problems.push_back(where + ".gamma_max = " + std::to_string(ced.gamma_max) +
                         ". Violated constraint: 1 <= gamma_max < inf");
    if (!(ced.epsilon > 0.0 && ced.epsilon < 1.0))
      problems.push_back(where + ".epsilon = " + std::to_string(ced.epsilon) +
                         ". Violated constraint: 0 < epsilon < 1");
    if (!single && (!(ced.barrier_c > 0.0) || !std::isfinite(ced.barrier_c)))
      problems.push_back(where + ".C = " + std::to_string(ced.barrier_c) + ". Violated constraint: 0 < C < inf");
  }
  return problems;
}

}  // namespace cedplan
