#include "cedplan/model/network.hpp"

#include <algorithm>

namespace cedplan {

Network::Network(std::string name, std::vector<Bus> buses, std::vector<Line> lines,
                 std::vector<Scenario> scenarios)
    : name_(std::move(name)),
      buses_(std::move(buses)),
      lines_(std::move(lines)),
      scenarios_(std::move(scenarios)) {
  // Build the incidence lists in CSR form, each bus's lines in line order.
  std::vector<std::size_t> degree(buses_.size(), 0);
  for (const Line& line : lines_) {
    ++degree[line.from.value()];
    ++degree[line.to.value()];
  }
  incidence_offset_.assign(buses_.size() + 1, 0);
  for (std::size_t b = 0; b < buses_.size(); ++b) incidence_offset_[b + 1] = incidence_offset_[b] + degree[b];
  incidences_.resize(incidence_offset_.back());
  std::vector<std::size_t> fill(incidence_offset_.begin(), incidence_offset_.end() - 1);
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    const Line& line = lines_[l];
    incidences_[fill[line.from.value()]++] = {LineIndex{l}, line.to};
    incidences_[fill[line.to.value()]++] = {LineIndex{l}, line.from};
  }
}

std::span<const Incidence> Network::incident(BusIndex b) const {
  return {incidences_.data() + incidence_offset_[b.value()],
          incidences_.data() + incidence_offset_[b.value() + 1]};
}

std::optional<BusIndex> Network::findBus(std::string_view id) const {
  const auto it = std::find_if(buses_.begin(), buses_.end(), [&](const Bus& b) { return b.id == id; });
  if (it == buses_.end()) return std::nullopt;
  return BusIndex{static_cast<std::size_t>(it - buses_.begin())};
}

std::optional<LineIndex> Network::findLine(std::string_view id) const {
  const auto it = std::find_if(lines_.begin(), lines_.end(), [&](const Line& l) { return l.id == id; });
  if (it == lines_.end()) return std::nullopt;
  return LineIndex{static_cast<std::size_t>(it - lines_.begin())};
}

const Scenario* Network::findScenario(std::string_view name) const {
  const auto it = std::find_if(scenarios_.begin(), scenarios_.end(),
                               [&](const Scenario& s) { return s.name == name; });
  return it == scenarios_.end() ? nullptr : &*it;
}

double Network::capacity(LineIndex l) const {
  const Line& line = lines_[l.value()];
  return line.susceptance * buses_[line.from.value()].voltage * buses_[line.to.value()].voltage;
}

BusIndex Network::otherEnd(LineIndex l, BusIndex b) const {
  const Line& line = lines_[l.value()];
  return line.from == b ? line.to : line.from;
}

std::optional<BusIndex> Network::infiniteBus() const {
  for (std::size_t b = 0; b < buses_.size(); ++b)
    if (buses_[b].kind == BusKind::Infinite) return BusIndex{b};
  return std::nullopt;
}

bool Network::isLossless() const {
  return std::none_of(lines_.begin(), lines_.end(), [](const Line& l) { return l.conductance > 0.0; });
}

}  // namespace cedplan
