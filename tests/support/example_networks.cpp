#include "support/example_networks.hpp"

#include <catch2/catch.hpp>
#include <limits>
#include <numbers>
#include <string>

namespace cedplan::testing {

namespace {
constexpr double kR = std::numbers::pi / 10.0;  // 0.3141592653589793 in the example files
constexpr double kInf = std::numeric_limits<double>::infinity();

Bus inverter(const char* id, double pg_min, double pg_max, double pl_max, double d_load = 0.001) {
  Bus bus;
  bus.id = id;
  bus.kind = BusKind::Inverter;
  bus.droop_gain = kR;
  bus.load_damping = d_load;
  bus.pg_min = pg_min;
  bus.pg_max = pg_max;
  bus.pl_max = pl_max;
  return bus;
}

Bus passive(const char* id, double pl_max, double d_load) {
  Bus bus;
  bus.id = id;
  bus.kind = BusKind::Network;
  bus.load_damping = d_load;
  bus.pl_max = pl_max;
  return bus;
}

Line line(std::size_t from1, std::size_t to1, double b, double pmax) {
  Line l;
  l.from = BusIndex{from1 - 1};
  l.to = BusIndex{to1 - 1};
  l.id = std::to_string(from1) + "-" + std::to_string(to1);
  l.susceptance = b;
  l.pmax = pmax;
  return l;
}

BusIndex bus1(std::size_t id) { return BusIndex{id - 1}; }
}  // namespace

Network sixBusRadial() {
  Scenario s;
  s.name = "load-shift-to-bus-4";
  s.duration = 40.0;
  s.initial.pref = {{bus1(1), 1.0}, {bus1(2), 1.0}, {bus1(3), 0.0}, {bus1(4), 0.0}, {bus1(5), 1.0}, {bus1(6), 1.0}};
  s.initial.pload = {{bus1(1), 0.0}, {bus1(2), 0.0}, {bus1(3), 1.25}, {bus1(4), 1.75}, {bus1(5), 0.5}, {bus1(6), 0.5}};
  s.steps = {{1.0, {{}, {{bus1(3), 0.25}, {bus1(4), 2.75}}}}};
  return Network("six-bus radial microgrid",
                 {inverter("1", 0, 1, 1), inverter("2", 0, 1, 1), inverter("3", -1, 1, 4),
                  inverter("4", -1, 1, 4), inverter("5", 0, 1, 1), inverter("6", 0, 1, 1)},
                 {line(1, 3, 2.0, 1.5), line(2, 3, 2.0, 1.5), line(3, 4, 1.5, 1.0), line(4, 5, 2.0, 1.5),
                  line(4, 6, 2.0, 1.5)},
                 {s});
}

Network gridTied3() {
  Bus grid;
  grid.id = "4";
  grid.kind = BusKind::Infinite;
  grid.pg_min = -kInf;
  grid.pg_max = kInf;
  grid.pl_max = 0.0;
  Scenario s;
  s.name = "table-6.6";
  s.duration = 35.0;
  s.initial.pref = {{bus1(1), 0.0}, {bus1(2), 0.0}};
  s.initial.pload = {{bus1(1), 0.0}, {bus1(2), 0.0}, {bus1(3), 0.0}};
  s.steps = {{5.0, {{{bus1(1), 1.0}}, {}}}, {15.0, {{}, {{bus1(3), 1.0}}}}, {25.0, {{}, {{bus1(3), 6.0}}}}};
  return Network("lossless three-bus grid-tied microgrid",
                 {inverter("1", 0, 1, 5), inverter("2", -2, 2, 6), passive("3", 6, 0.001), grid},
                 {line(1, 2, 20.0, 7.0), line(2, 3, 20.0, 7.0), line(2, 4, 4.0, 3.5)}, {s});
}

Network star6() {
  return Network("six-bus star network",
                 {passive("1", 5, 0.01), inverter("2", -1, 1, 1), inverter("3", -1, 1, 1),
                  inverter("4", -1, 1, 1), inverter("5", -1, 1, 1), inverter("6", -1, 1, 1)},
                 {line(1, 2, 2.5, 2.0), line(1, 3, 2.5, 2.0), line(1, 4, 2.5, 2.0), line(1, 5, 2.5, 2.0),
                  line(1, 6, 2.5, 2.0)});
}

Network sixBusMeshed() {
  return Network("six-bus meshed network",
                 {inverter("1", -1, 1, 1), inverter("2", -1, 1, 1), inverter("3", -1, 1, 1),
                  passive("4", 2, 0.01), passive("5", 2, 0.01), passive("6", 1.5, 0.01)},
                 {line(4, 1, 3.0, 2.5), line(4, 2, 3.0, 2.5), line(5, 3, 3.0, 2.5), line(5, 4, 1.0, 0.8),
                  line(6, 4, 0.5, 0.4), line(6, 5, 2.5, 2.0)});
}

LineIndex lineId(const Network& network, const char* id) {
  const auto l = network.findLine(id);
  REQUIRE(l.has_value());
  return *l;
}

BusIndex busId(const Network& network, const char* id) {
  const auto b = network.findBus(id);
  REQUIRE(b.has_value());
  return *b;
}

Network twoInverters(double load_damping, double pmax) {
  Bus a;
  a.id = "a";
  a.kind = BusKind::Inverter;
  a.droop_gain = 0.5;
  a.load_damping = load_damping;
  a.pg_min = -1;
  a.pg_max = 1;
  a.pl_max = 1;
  Bus b = a;
  b.id = "b";
  b.droop_gain = 0.25;
  return Network("pair", {a, b}, {{"a-b", BusIndex{0}, BusIndex{1}, 3.0, pmax, 0.0}}, {});
}

}  // namespace cedplan::testing
