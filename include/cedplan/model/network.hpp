#pragma once
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cedplan/model/bus.hpp"
#include "cedplan/model/ids.hpp"
#include "cedplan/model/line.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

// One end of a line seen from a bus: the line and the bus at its other end.
struct Incidence {
  LineIndex line;
  BusIndex neighbor;
};

// Graph G = (V, E) with bus parameters and the expected operating range (Def. 3.1, 5.1).
// Immutable after construction. Construction does not validate: see checkNetwork().
class Network {
 public:
  Network() = default;
  Network(std::string name, std::vector<Bus> buses, std::vector<Line> lines,
          std::vector<Scenario> scenarios = {});

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] std::size_t numBuses() const { return buses_.size(); }
  [[nodiscard]] std::size_t numLines() const { return lines_.size(); }
  [[nodiscard]] const Bus& bus(BusIndex b) const { return buses_[b.value()]; }
  [[nodiscard]] const Line& line(LineIndex l) const { return lines_[l.value()]; }
  [[nodiscard]] const std::vector<Bus>& buses() const { return buses_; }
  [[nodiscard]] const std::vector<Line>& lines() const { return lines_; }
  [[nodiscard]] const std::vector<Scenario>& scenarios() const { return scenarios_; }

  // Lines incident to bus b, in line order.
  [[nodiscard]] std::span<const Incidence> incident(BusIndex b) const;

  [[nodiscard]] std::optional<BusIndex> findBus(std::string_view id) const;
  [[nodiscard]] std::optional<LineIndex> findLine(std::string_view id) const;
  [[nodiscard]] const Scenario* findScenario(std::string_view name) const;

  // Transfer capacity C = B * V_from * V_to (eq. 2).
  [[nodiscard]] double capacity(LineIndex l) const;
  // The end of line l that is not b.
  [[nodiscard]] BusIndex otherEnd(LineIndex l, BusIndex b) const;

  [[nodiscard]] bool isRadial() const { return lines_.size() + 1 == buses_.size(); }
  // No line has a conductance G > 0: the model the theorems (3.1, 5.1, 6.1) are proven for.
  [[nodiscard]] bool isLossless() const;
  [[nodiscard]] std::optional<BusIndex> infiniteBus() const;

 private:
  std::string name_;
  std::vector<Bus> buses_;
  std::vector<Line> lines_;
  std::vector<Scenario> scenarios_;
  std::vector<std::size_t> incidence_offset_;  // CSR: incidences_ of bus b are [off[b], off[b+1])
  std::vector<Incidence> incidences_;
};

}  // namespace cedplan
