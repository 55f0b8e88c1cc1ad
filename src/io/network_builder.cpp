#include "io/network_builder.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

namespace cedplan::io::detail {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool isKind(const YamlNode* node, YamlNode::Kind kind) { return node != nullptr && node->kind == kind; }

// The text of a string scalar (as the schema check sees it: .nan/.inf are strings too).
std::optional<std::string> stringOf(const YamlNode* node) {
  if (node == nullptr || !isJsonString(*node)) return std::nullopt;
  return std::string(node->text);
}

// Bus ids are strings or integers; an integer id is its decimal text ("1").
std::optional<std::string> idText(const YamlNode& object, std::string_view key) {
  const YamlNode* value = memberValue(&object, key);
  if (value == nullptr) return std::nullopt;
  if (isScalarOf(*value, ScalarType::Int)) return std::to_string(value->int_value);
  return stringOf(value);
}

// A finite number: an integer or a finite float.
std::optional<double> numberOf(const YamlNode* node) {
  if (node == nullptr) return std::nullopt;
  if (isScalarOf(*node, ScalarType::Int)) return static_cast<double>(node->int_value);
  if (isFiniteFloat(*node)) return node->float_value;
  return std::nullopt;
}

double numberOr(const YamlNode& object, std::string_view key, double fallback) {
  return numberOf(memberValue(&object, key)).value_or(fallback);
}

std::optional<BusKind> kindOf(const YamlNode& bus) {
  const std::optional<std::string> kind = stringOf(memberValue(&bus, "kind"));
  if (!kind) return std::nullopt;
  return parseEnum<BusKind>(*kind);
}

class Builder {
 public:
  explicit Builder(const LocatedDocument& document) : document_(document) {}

  BuiltNetwork build() {
    const YamlNode* root = document_.root();
    const YamlNode* buses = memberValue(root, "buses");
    if (!isKind(buses, YamlNode::Kind::Sequence)) return std::move(result_);
    const YamlNode* lines = memberValue(root, "lines");
    if (!isKind(lines, YamlNode::Kind::Sequence)) result_.complete = false;
    readBuses(*buses);
    if (isKind(lines, YamlNode::Kind::Sequence)) readLines(*lines);
    if (const YamlNode* scenarios = memberValue(root, "scenarios"); isKind(scenarios, YamlNode::Kind::Sequence))
      readScenarios(*scenarios);
    result_.network.emplace(stringOf(memberValue(root, "name")).value_or(std::string()), std::move(buses_),
                            std::move(lines_), std::move(scenarios_));
    return std::move(result_);
  }

 private:
  void readBuses(const YamlNode& buses) {
    for (std::size_t i = 0; i < buses.items.size(); ++i) {
      const YamlNode& entry = *buses.items[i];
      const bool is_object = entry.kind == YamlNode::Kind::Mapping;
      const std::optional<std::string> id = is_object ? idText(entry, "id") : std::nullopt;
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

  void readLines(const YamlNode& lines) {
    for (std::size_t i = 0; i < lines.items.size(); ++i) {
      const YamlNode& entry = *lines.items[i];
      const std::string position = std::to_string(i);
      const bool is_object = entry.kind == YamlNode::Kind::Mapping;
      const std::optional<std::string> from_id = is_object ? idText(entry, "from") : std::nullopt;
      const std::optional<std::string> to_id = is_object ? idText(entry, "to") : std::nullopt;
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
      if (const std::optional<std::string> at = stringOf(memberValue(&entry, "limit_at")))
        line.limit_at = parseEnum<LimitAt>(*at).value_or(LimitAt::Both);  // other text: a schema error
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
      item_path.emplace_back(item.key);
      const auto bus = resolve(std::string(item.key), item_path, PathIndex::Anchor::Key, referrer);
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

  void readScenarios(const YamlNode& scenarios) {
    for (std::size_t i = 0; i < scenarios.items.size(); ++i) {
      const YamlNode& entry = *scenarios.items[i];
      if (entry.kind != YamlNode::Kind::Mapping) continue;
      const std::string position = std::to_string(i);
      Scenario scenario;
      scenario.name = stringOf(memberValue(&entry, "name")).value_or(std::string());
      scenario.duration = numberOr(entry, "duration", 0.0);
      const std::string referrer = "scenario '" + scenario.name + "'";
      scenario.initial = readChange({"scenarios", position, "initial"}, referrer);
      const DocumentPath state_path{"scenarios", position, "initial", "state"};
      if (const std::optional<PathIndex::Entry> state = document_.index.find(state_path);
          state && state->node->kind == YamlNode::Kind::Mapping) {
        DocumentPath angles = state_path;
        angles.emplace_back("angles");
        DocumentPath frequencies = state_path;
        frequencies.emplace_back("frequencies");
        scenario.state = InitialState{readInjections(angles, referrer), readInjections(frequencies, referrer)};
      }
      if (const YamlNode* steps = memberValue(&entry, "steps"); isKind(steps, YamlNode::Kind::Sequence)) {
        for (std::size_t k = 0; k < steps->items.size(); ++k) {
          const YamlNode& step_entry = *steps->items[k];
          if (step_entry.kind != YamlNode::Kind::Mapping) continue;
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

  const LocatedDocument& document_;
  BuiltNetwork result_;
  std::vector<Bus> buses_;
  std::vector<Line> lines_;
  std::vector<Scenario> scenarios_;
  std::map<std::string, BusIndex> bus_by_id_;
  bool all_bus_ids_known_ = true;
};

}  // namespace

BuiltNetwork buildNetwork(const LocatedDocument& document) { return Builder(document).build(); }

}  // namespace cedplan::io::detail
