#include "cedplan/model/bus.hpp"

#include <limits>

namespace cedplan {

double damping(const Bus& bus) {
  switch (bus.kind) {
    case BusKind::Inverter: return 1.0 / bus.droop_gain + bus.load_damping;
    case BusKind::Network: return bus.load_damping;
    case BusKind::Infinite: return std::numeric_limits<double>::infinity();
  }
  return bus.load_damping;
}

double inverseDamping(const Bus& bus) {
  return bus.kind == BusKind::Infinite ? 0.0 : 1.0 / damping(bus);
}

}  // namespace cedplan
