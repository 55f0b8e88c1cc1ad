#include "analysis/cut_injections.hpp"

#include <cmath>
#include <optional>

namespace cedplan::detail {

bool cutInputsUsable(const Network& network, const Injections& inputs) {
  const std::size_t n = network.numBuses();
  if (inputs.pref.size() != n || inputs.pload.size() != n) return false;
  const bool grid_tied = network.infiniteBus().has_value();
  double total_damping = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Bus& bus = network.bus(BusIndex{k});
    if (bus.kind == BusKind::Infinite) continue;
    if (!std::isfinite(inputs.pref[k]) || !std::isfinite(inputs.pload[k])) return false;
    if (!grid_tied) {
      const double d = damping(bus);
      if (!std::isfinite(d) || d < 0.0) return false;
      total_damping += d;
    }
  }
  if (!grid_tied && !(total_damping > 0.0 && std::isfinite(total_damping))) return false;
  for (std::size_t l = 0; l < network.numLines(); ++l) {
    const double c = network.capacity(LineIndex{l});
    if (!std::isfinite(c) || c < 0.0) return false;
  }
  return true;
}

AgreementInjections agreementInjections(const Network& network, const Injections& inputs) {
  const std::size_t n = network.numBuses();
  const std::optional<BusIndex> grid = network.infiniteBus();
  AgreementInjections result;
  result.a.assign(n, 0.0);

  if (grid) {
    double absorbed = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      if (network.bus(BusIndex{k}).kind == BusKind::Infinite) continue;
      result.a[k] = inputs.pref[k] - inputs.pload[k];
      absorbed -= result.a[k];
    }
    result.a[grid->value()] = absorbed;
    return result;
  }

  double net = 0.0;
  double total_damping = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    net += inputs.pref[k] - inputs.pload[k];
    total_damping += damping(network.bus(BusIndex{k}));
  }
  result.delta_omega_com = net / total_damping;
  for (std::size_t k = 0; k < n; ++k)
    result.a[k] = inputs.pref[k] - inputs.pload[k] - damping(network.bus(BusIndex{k})) * result.delta_omega_com;
  return result;
}

}  // namespace cedplan::detail
