#include "cedplan/model/validation.hpp"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <map>
#include <optional>
#include <queue>
#include <string>
#include <utility>

#include "cedplan/model/scenario_range.hpp"

namespace cedplan {

namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  return buffer;
}

std::string quoted(const std::string& id) { return "'" + id + "'"; }

class ProblemList {
 public:
  void add(ElementRef element, std::string key, std::string what, std::string expected,
           std::optional<BusIndex> bus = std::nullopt) {
    problems_.push_back({element, std::move(key), std::move(what), std::move(expected), bus});
  }
  [[nodiscard]] std::vector<ModelProblem> take() { return std::move(problems_); }

 private:
  std::vector<ModelProblem> problems_;
};

ElementRef busRef(std::size_t b) { return {ElementRef::Kind::Bus, b}; }
ElementRef lineRef(std::size_t l) { return {ElementRef::Kind::Line, l}; }
ElementRef scenarioRef(std::size_t s) { return {ElementRef::Kind::Scenario, s}; }

void checkBusParameters(const Bus& bus, std::size_t b, ProblemList& problems) {
  const std::string name = "bus " + quoted(bus.id);
  if (!std::isfinite(bus.voltage) || bus.voltage <= 0)
    problems.add(busRef(b), "V", "voltage V = " + number(bus.voltage) + " of " + name + " is not positive",
                 "V > 0 (voltage magnitude in p.u.)");
  if (bus.kind == BusKind::Infinite) return;  // generation is unbounded (+-inf) by definition

  if (bus.kind == BusKind::Inverter && (!std::isfinite(bus.droop_gain) || bus.droop_gain <= 0))
    problems.add(busRef(b), "R", "droop gain R = " + number(bus.droop_gain) + " of " + name + " is not positive",
                 "R > 0 in rad/s per p.u. (eq. 4)");
  if (!std::isfinite(bus.load_damping) || bus.load_damping < 0)
    problems.add(busRef(b), "D_load", "D_load = " + number(bus.load_damping) + " of " + name + " is negative",
                 "D_load >= 0 (load frequency dependence D', eq. 3)");
  else if (bus.kind == BusKind::Network && bus.load_damping <= 0)
    problems.add(busRef(b), "D_load", "D_load = " + number(bus.load_damping) + " at network " + name,
                 "D_load > 0 at a network bus (its D_k = D'_k must be positive, Definition 3.1.C)");

  const bool range_finite = std::isfinite(bus.pg_min) && std::isfinite(bus.pg_max);
  if (!std::isfinite(bus.pg_min))
    problems.add(busRef(b), "pg_min", "pg_min of " + name + " is not a finite number",
                 "a finite lower generation bound (only an infinite bus has unbounded generation)");
  if (!std::isfinite(bus.pg_max))
    problems.add(busRef(b), "pg_max", "pg_max of " + name + " is not a finite number",
                 "a finite upper generation bound (only an infinite bus has unbounded generation)");
  if (range_finite && bus.pg_min > bus.pg_max)
    problems.add(busRef(b), "pg_min",
                 "pg_min = " + number(bus.pg_min) + " exceeds pg_max = " + number(bus.pg_max) + " at " + name,
                 "pg_min <= pg_max (generation range, Definition 5.1)");
  if (!std::isfinite(bus.pl_max) || bus.pl_max < 0)
    problems.add(busRef(b), "pl_max", "pl_max = " + number(bus.pl_max) + " of " + name + " is negative",
                 "pl_max >= 0 (load range [0, pl_max], Definition 5.1)");
}

void checkBuses(const Network& network, ProblemList& problems) {
  if (network.numBuses() == 0) problems.add({}, "buses", "the network has no buses", "at least one bus");
  std::map<std::string, std::size_t> first_with_id;
  std::optional<std::size_t> infinite;
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    const Bus& bus = network.buses()[b];
    if (bus.id.empty()) problems.add(busRef(b), "id", "empty bus id", "a non-empty string or an integer");
    if (const auto [it, inserted] = first_with_id.emplace(bus.id, b); !inserted)
      problems.add(busRef(b), "id", "duplicate bus id " + quoted(bus.id), "unique bus ids (it is also bus #" +
                                                                             std::to_string(it->second + 1) + ")");
    if (bus.kind == BusKind::Infinite) {
      if (infinite)
        problems.add(busRef(b), "kind",
                     "second infinite bus " + quoted(bus.id) + " (bus " +
                         quoted(network.buses()[*infinite].id) + " is infinite too)",
                     "at most one infinite bus: several stiff grid connections are not supported");
      else
        infinite = b;
    }
    checkBusParameters(bus, b, problems);
  }
}

bool hasValidVoltages(const Network& network, const Line& line) {
  const auto valid = [&](BusIndex b) {
    const double v = network.bus(b).voltage;
    return std::isfinite(v) && v > 0;  // else reported at the bus
  };
  return valid(line.from) && valid(line.to);
}

// Lemma 3.4: 0 < pmax < C = B * V_from * V_to.
void checkLineParameters(const Network& network, std::size_t l, ProblemList& problems) {
  const Line& line = network.lines()[l];
  const std::string name = "line " + quoted(line.id);
  const bool b_ok = std::isfinite(line.susceptance) && line.susceptance > 0;
  if (!b_ok)
    problems.add(lineRef(l), "B", "B = " + number(line.susceptance) + " of " + name + " is not positive",
                 "B > 0 (series admittance magnitude in p.u.)");
  if (!std::isfinite(line.pmax) || line.pmax <= 0) {
    problems.add(lineRef(l), "pmax", "pmax = " + number(line.pmax) + " of " + name + " is not positive",
                 "0 < pmax < B*V_from*V_to (Lemma 3.4)");
  } else if (b_ok && hasValidVoltages(network, line)) {
    const double capacity = network.capacity(LineIndex{l});
    if (line.pmax >= capacity)
      problems.add(lineRef(l), "pmax",
                   "pmax = " + number(line.pmax) + " of " + name + " is not below its transfer capacity C = " +
                       "B*V_from*V_to = " + number(capacity),
                   "0 < pmax < C strictly (Lemma 3.4: the safe region must lie inside the principal region)");
  }
  if (!std::isfinite(line.conductance) || line.conductance < 0)
    problems.add(lineRef(l), "G", "G = " + number(line.conductance) + " of " + name + " is negative",
                 "G >= 0 (conductance in p.u.)");
}

void checkLines(const Network& network, ProblemList& problems) {
  std::map<std::string, std::size_t> first_with_id;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> first_on_pair;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const Line& line = network.lines()[l];
    const std::string name = "line " + quoted(line.id);
    if (line.id.empty()) problems.add(lineRef(l), "id", "empty line id", "a non-empty id");
    if (const auto [it, inserted] = first_with_id.emplace(line.id, l); !inserted)
      problems.add(lineRef(l), "id", "duplicate line id " + quoted(line.id),
                   "unique line ids (it is also line #" + std::to_string(it->second + 1) + ")");
    const std::size_t from = line.from.value();
    const std::size_t to = line.to.value();
    if (from >= network.numBuses() || to >= network.numBuses()) {
      problems.add(lineRef(l), from >= network.numBuses() ? "from" : "to", name + " refers to a bus that does not exist",
                   "the id of a listed bus");
      continue;
    }
    if (from == to) {
      problems.add(lineRef(l), "to", name + " connects bus " + quoted(network.buses()[from].id) + " to itself",
                   "from and to name two different buses");
    } else if (const auto [it, inserted] = first_on_pair.emplace(std::minmax(from, to), l); !inserted) {
      problems.add(lineRef(l), "to",
                   name + " joins the same buses " + quoted(network.buses()[from].id) + " and " +
                       quoted(network.buses()[to].id) + " as line " + quoted(network.lines()[it->second].id),
                   "at most one line per pair of buses (combine parallel lines into one with the summed B)");
    }
    checkLineParameters(network, l, problems);
  }
}

// Definition 3.1: G is connected.
void checkConnected(const Network& network, ProblemList& problems) {
  const std::size_t n = network.numBuses();
  if (n == 0) return;
  std::vector<bool> reached(n, false);
  std::queue<std::size_t> frontier;
  reached[0] = true;
  frontier.push(0);
  while (!frontier.empty()) {
    const std::size_t b = frontier.front();
    frontier.pop();
    for (const Incidence& incidence : network.incident(BusIndex{b})) {
      const std::size_t other = incidence.neighbor.value();
      if (!reached[other]) {
        reached[other] = true;
        frontier.push(other);
      }
    }
  }
  std::string unreachable;
  std::size_t count = 0;
  constexpr std::size_t kNamed = 20;
  for (std::size_t b = 0; b < n; ++b) {
    if (reached[b]) continue;
    if (count < kNamed) unreachable += (count == 0 ? "" : ", ") + quoted(network.buses()[b].id);
    ++count;
  }
  if (count == 0) return;
  if (count > kNamed) unreachable += ", ... (" + std::to_string(count) + " in all)";
  problems.add({}, "lines",
               "the network is not connected: " + std::string(count == 1 ? "bus " : "buses ") + unreachable +
                   " cannot be reached from bus " + quoted(network.buses()[0].id),
               "a connected graph (Definition 3.1): add lines that join every bus");
}

void checkChange(const InputChange& change, std::size_t num_buses, const std::string& prefix, std::size_t s,
                 const std::string& where, ProblemList& problems) {
  const auto check = [&](const std::vector<std::pair<BusIndex, double>>& values, const char* field) {
    for (const auto& [bus, value] : values) {
      if (bus.value() >= num_buses)
        problems.add(scenarioRef(s), prefix + field, where + " names a bus that does not exist", "the id of a listed bus");
      else if (!std::isfinite(value))
        problems.add(scenarioRef(s), prefix + field, where + " has a value that is not a finite number",
                     "finite powers in p.u.");
    }
  };
  check(change.pref, "pref");
  check(change.pload, "pload");
}

// The given start of a scenario: an angle for every bus but an infinite one (the reference),
// finite angles and frequencies.
void checkInitialState(const Network& network, const InitialState& state, std::size_t s, const std::string& name,
                       ProblemList& problems) {
  constexpr std::size_t kNamed = 20;
  std::vector<bool> named(network.numBuses(), false);
  const auto check = [&](const std::vector<std::pair<BusIndex, double>>& values, const char* field, const char* unit,
                         bool mark) {
    for (const auto& [bus, value] : values) {
      if (bus.value() >= network.numBuses()) {
        problems.add(scenarioRef(s), std::string("initial.state.") + field,
                     "the initial state of " + name + " names a bus that does not exist", "the id of a listed bus");
      } else if (!std::isfinite(value)) {
        problems.add(scenarioRef(s), std::string("initial.state.") + field,
                     "the initial state of " + name + " has a value that is not a finite number",
                     std::string("finite values in ") + unit);
      } else if (mark) {
        named[bus.value()] = true;
      }
    }
  };
  check(state.angles, "angles", "rad", true);
  check(state.frequencies, "frequencies", "rad/s", false);
  std::string missing;
  std::size_t count = 0;
  for (std::size_t b = 0; b < network.numBuses(); ++b) {
    if (named[b] || network.buses()[b].kind == BusKind::Infinite) continue;
    if (++count <= kNamed) missing += (missing.empty() ? "" : ", ") + quoted(network.buses()[b].id);
  }
  if (count > kNamed) missing += ", ... (" + std::to_string(count) + " in all)";
  if (count > 0)
    problems.add(scenarioRef(s), "initial.state.angles",
                 "the initial state of " + name + " gives no angle for " + (count == 1 ? "bus " : "buses ") + missing,
                 "an angle in rad for every bus (only an infinite bus, the reference at 0, may be left out)");
}

void checkScenarios(const Network& network, ProblemList& problems) {
  std::map<std::string, std::size_t> first_with_name;
  for (std::size_t s = 0; s < network.scenarios().size(); ++s) {
    const Scenario& scenario = network.scenarios()[s];
    const std::string name = "scenario " + quoted(scenario.name);
    if (scenario.name.empty()) problems.add(scenarioRef(s), "name", "empty scenario name", "a non-empty name");
    if (const auto [it, inserted] = first_with_name.emplace(scenario.name, s); !inserted)
      problems.add(scenarioRef(s), "name", "duplicate scenario name " + quoted(scenario.name), "unique scenario names");
    const bool duration_ok = std::isfinite(scenario.duration) && scenario.duration > 0;
    if (!duration_ok)
      problems.add(scenarioRef(s), "duration", "duration = " + number(scenario.duration) + " s of " + name +
                                                   " is not positive", "duration > 0 in s");
    checkChange(scenario.initial, network.numBuses(), "initial.", s, "the initial inputs of " + name, problems);
    if (scenario.state) checkInitialState(network, *scenario.state, s, name, problems);
    double previous = 0.0;
    for (std::size_t k = 0; k < scenario.steps.size(); ++k) {
      const ScenarioStep& step = scenario.steps[k];
      const std::string key = "steps[" + std::to_string(k) + "].";
      const std::string where = "step " + std::to_string(k + 1) + " of " + name;
      if (!std::isfinite(step.at) || step.at < 0 || (duration_ok && step.at > scenario.duration))
        problems.add(scenarioRef(s), key + "at",
                     where + " at t = " + number(step.at) + " s lies outside [0, " + number(scenario.duration) + "] s",
                     "0 <= at <= duration");
      else if (step.at < previous)
        problems.add(scenarioRef(s), key + "at",
                     where + " at t = " + number(step.at) + " s comes after a step at t = " + number(previous) + " s",
                     "steps in non-decreasing order of 'at'");
      if (std::isfinite(step.at)) previous = std::max(previous, step.at);
      checkChange(step.change, network.numBuses(), key, s, where, problems);
    }
  }
}

std::string rangeText(InputRange range) { return "[" + number(range.min) + ", " + number(range.max) + "]"; }

void checkScenarioRange(const Network& network, std::size_t s, ProblemList& problems) {
  const Scenario& scenario = network.scenarios()[s];
  for (const OutsideRangeInput& x : inputsOutsideRange(network, scenario)) {
    const std::string& bus_id = network.bus(x.bus).id;
    const char* input = toString(x.input);
    const std::string key =
        (x.step ? "steps[" + std::to_string(*x.step) + "]." : std::string("initial.")) + input + "." + bus_id;
    const std::string when = x.step
                                 ? " at step " + std::to_string(*x.step + 1) + " (t = " + number(x.at) + " s)"
                                 : std::string(x.named ? "" : " (not named, so 0)");
    const std::string rule =
        x.input == ScenarioInput::Pref ? "pg_min <= pref <= pg_max" : "0 <= pload <= pl_max";
    problems.add(scenarioRef(s), key,
                 "scenario " + quoted(scenario.name) + ": " + (x.step ? "" : "initial ") + input +
                     " of bus " + quoted(bus_id) + " = " + number(x.value) + when +
                     " lies outside its range " + rangeText(x.range),
                 rule + " at the bus (the expected operating range, SPEC §3)", x.bus);
  }
}

}  // namespace

std::vector<ModelProblem> checkScenarioRanges(const Network& network) {
  ProblemList problems;
  for (std::size_t s = 0; s < network.scenarios().size(); ++s) checkScenarioRange(network, s, problems);
  return problems.take();
}

std::vector<ModelProblem> checkNetwork(const Network& network) {
  ProblemList problems;
  checkBuses(network, problems);
  checkLines(network, problems);
  checkConnected(network, problems);
  checkScenarios(network, problems);
  return problems.take();
}

}  // namespace cedplan
