#pragma once
#include "cedplan/model/enum_names.hpp"
#include <string>

namespace cedplan {

// Definition 3.1 / 6.1 bus kinds.
enum class BusKind {
  Inverter,  // droop (or, after design, CED) voltage-source inverter
  Network,   // passive bus: no inverter, D_k = D'_k > 0
  Infinite,  // stiff grid: fixed angle and frequency, D = infinity
};

template <>
struct EnumNames<BusKind> {
  static constexpr std::array<EnumName<BusKind>, 3> entries{{{BusKind::Inverter, "inverter"}, {BusKind::Network, "network"}, {BusKind::Infinite, "infinite"}}};
};

// One bus with its parameters and its part of the expected operating range (Definition 5.1).
// Units: p.u. for powers, rad/s per p.u. for R, p.u. per rad/s for D'.
struct Bus {
  std::string id;                 // user-facing id (YAML integers are kept as their text)
  BusKind kind = BusKind::Inverter;
  double voltage = 1.0;           // V_k, constant
  double droop_gain = 0.0;        // R_k > 0, inverters only (eq. 4)
  double load_damping = 0.0;      // D'_k >= 0 (eq. 3)
  double pg_min = 0.0;            // generation range; -inf at an infinite bus
  double pg_max = 0.0;            // +inf at an infinite bus
  double pl_max = 0.0;            // load range [0, pl_max]
};

// Total damping coefficient D_k = 1/R_k + D'_k (eq. 7); +infinity at an infinite bus.
[[nodiscard]] double damping(const Bus& bus);

// 1/D_k, with 1/D = 0 at an infinite bus (eqs. 144-145, 157).
[[nodiscard]] double inverseDamping(const Bus& bus);

}  // namespace cedplan
