#include "io/network_builder.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

namespace cedplan::io::detail {

namespace {

using nlohmann::json;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Bus ids are strings or integers; an integer id is its decimal text ("1").
std::optional<std::string> idText(const json& object, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) return std::nullopt;
  if (it->is_string()) return it->get<std::string>();
  if (it->is_number_integer()) return std::to_string(it->get<std::int64_t>());
  return std::nullopt;
}

double numberOr(const json& object, const char* key, double fallback) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : fallback;
}

std::optional<BusKind> kindOf(const json& bus) {
  const auto it = bus.find("kind");
  if (it == bus.end() || !it->is_string()) return std::nullopt;
  return parseEnum<BusKind>(it->get<std::string>());
}

const json* member(const json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

class Builder {
 public:
  explicit Builder(const JsonDocument& document) : document_(document) {}

  BuiltNetwork build() {
    const json& root = document_.json;
    const json* buses = member(root, "buses");
    if (!root.is_object() || buses == nullptr || !buses->is_array()) return std::move(result_);
    const json* lines = member(root, "lines");
    if (lines == nullptr || !lines->is_array()) result_.complete = false;
    readBuses(*buses);
    if (lines != nullptr && lines->is_array()) readLines(*lines);
    if (const json* scenarios = member(root, "scenarios"); scenarios != nullptr && scenarios->is_array())
      readScenarios(*scenarios);
    const json* name = member(root, "name");
    result_.network.emplace(name != nullptr && name->is_string() ? name->get<std::string>() : std::string(),
                            std::move(buses_), std::move(lines_), std::move(scenarios_));
    return std::move(result_);
  }

 private:
  void readBuses(const json& buses) {
    for (std::size_t i = 0; i < buses.size(); ++i) {
      const json& entry = buses[i];
      const std::optional<std::string> id = entry.is_object() ? idText(entry, "id") : std::nullopt;
      if (!id) {
        result_.complete = false;
        all_bus_ids_known_ = false;
        continue;
      }
      Bus bus;
      bus.id = *id;
      bus.kind = kindOf(entry).value_or(BusKind::Inverter);
      bus.voltage = numberOr(entry, "V", 1.0);
      bus.pl_max = numberOr(entry, "pl_max", 0.0);
      if (bus.kind == BusKind::Infinite) {
        bus.pg_min = -kInfinity;
        bus.pg_max = kInfinity;
      } else {
        bus.droop_gain = bus.kind == BusKind::Inverter ? numberOr(entry, "R", 0.0) : 0.0;
        bus.load_damping = numberOr(entry, "D_load", 0.0);
        bus.pg_min = numberOr(entry, "pg_min", 0.0);
        bus.pg_max = numberOr(entry, "pg_max", 0.0);
      }
      // The first bus with an id wins; a duplicate id (reported by checkNetwork) makes every
      // reference to it ambiguous, so network-wide checks cannot run.
      if (!bus_by_id_.emplace(bus.id, BusIndex{buses_.size()}).second) result_.complete = false;
      buses_.push_back(std::move(bus));
      result_.bus_source.push_back(i);
    }
  }

  std::string knownIds() const {
    std::string text;
    std::size_t count = 0;
    constexpr std::size_t kShown = 12;
    for (const Bus& bus : buses_) {
      if (count == kShown) {
        text += ", ...";
        break;
      }
      text += (count++ == 0 ? "" : ", ") + bus.id;
    }
    return text;
  }

  // The bus an id refers to, or a "dangling reference" problem at `path`.
  std::optional<BusIndex> resolve(const std::string& id, const DocumentPath& path, PathIndex::Anchor anchor,
                                  const std::string& referrer) {
    if (const auto it = bus_by_id_.find(id); it != bus_by_id_.end()) return it->second;
    if (!all_bus_ids_known_) return std::nullopt;  // it may name the bus whose id is unusable
    result_.problems.push_back({document_.index.position(path, anchor),
                                referrer + " refers to unknown bus '" + id + "'",
                                document_.index.keyText(path), "the id of a bus listed under 'buses' (" + knownIds() + ")"});
    result_.problem_paths.push_back(path);
    return std::nullopt;
  }

  void readLines(const json& lines) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const json& entry = lines[i];
      const std::string position = std::to_string(i);
      const std::optional<std::string> from_id = entry.is_object() ? idText(entry, "from") : std::nullopt;
      const std::optional<std::string> to_id = entry.is_object() ? idText(entry, "to") : std::nullopt;
      if (!from_id || !to_id) {
        result_.complete = false;
        continue;
      }
      const std::string id = idText(entry, "id").value_or(*from_id + "-" + *to_id);
      const std::string referrer = "line '" + id + "'";
      const auto from = resolve(*from_id, {"lines", position, "from"}, PathIndex::Anchor::Value, referrer);
      const auto to = resolve(*to_id, {"lines", position, "to"}, PathIndex::Anchor::Value, referrer);
      if (!from || !to) {
        result_.complete = false;
        continue;
      }
      Line line;
      line.id = id;
      line.from = *from;
      line.to = *to;
      line.susceptance = numberOr(entry, "B", 0.0);
      line.pmax = numberOr(entry, "pmax", 0.0);
      line.conductance = numberOr(entry, "G", 0.0);
      lines_.push_back(std::move(line));
      result_.line_source.push_back(i);
    }
  }

  // Injection maps are read from the YAML tree to keep the file's order.
  std::vector<std::pair<BusIndex, double>> readInjections(const DocumentPath& path, const std::string& referrer) {
    std::vector<std::pair<BusIndex, double>> values;
    const std::optional<PathIndex::Entry> entry = document_.index.find(path);
    if (!entry || entry->node->kind != YamlNode::Kind::Mapping) return values;
    for (const YamlMember& item : entry->node->members) {
      DocumentPath item_path = path;
      item_path.push_back(item.key);
      const auto bus = resolve(item.key, item_path, PathIndex::Anchor::Key, referrer);
      const YamlNode& value = *item.value;
      const bool is_number = value.kind == YamlNode::Kind::Scalar &&
                             (value.scalar_type == ScalarType::Int || value.scalar_type == ScalarType::Float);
      if (!bus || !is_number) continue;
      values.emplace_back(*bus, value.scalar_type == ScalarType::Int ? static_cast<double>(value.int_value)
                                                                      : value.float_value);
    }
    return values;
  }

  InputChange readChange(const DocumentPath& path, const std::string& referrer) {
    InputChange change;
    DocumentPath pref = path;
    pref.push_back("pref");
    DocumentPath pload = path;
    pload.push_back("pload");
    change.pref = readInjections(pref, referrer);
    change.pload = readInjections(pload, referrer);
    return change;
  }

  void readScenarios(const json& scenarios) {
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      const json& entry = scenarios[i];
      if (!entry.is_object()) continue;
      const std::string position = std::to_string(i);
      Scenario scenario;
      const json* name = member(entry, "name");
      scenario.name = name != nullptr && name->is_string() ? name->get<std::string>() : std::string();
      scenario.duration = numberOr(entry, "duration", 0.0);
      const std::string referrer = "scenario '" + scenario.name + "'";
      scenario.initial = readChange({"scenarios", position, "initial"}, referrer);
      if (const json* steps = member(entry, "steps"); steps != nullptr && steps->is_array()) {
        for (std::size_t k = 0; k < steps->size(); ++k) {
          const json& step_entry = (*steps)[k];
          if (!step_entry.is_object()) continue;
          ScenarioStep step;
          step.at = numberOr(step_entry, "at", 0.0);
          step.change = readChange({"scenarios", position, "steps", std::to_string(k)}, referrer);
          scenario.steps.push_back(std::move(step));
        }
      }
      scenarios_.push_back(std::move(scenario));
      result_.scenario_source.push_back(i);
    }
  }

  const JsonDocument& document_;
  BuiltNetwork result_;
  std::vector<Bus> buses_;
  std::vector<Line> lines_;
  std::vector<Scenario> scenarios_;
  std::map<std::string, BusIndex> bus_by_id_;
  bool all_bus_ids_known_ = true;
};

}  // namespace

BuiltNetwork buildNetwork(const JsonDocument& document) { return Builder(document).build(); }

}  // namespace cedplan::io::detail
