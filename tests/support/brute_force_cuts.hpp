#pragma once
// Oracle for the Theorem 3.1 cut check: enumerates every cut of a small network (N <= 20).
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan::testing {

struct BruteForceCuts {
  double delta_omega_com = 0.0;  // eq. (14), 0 with an infinite bus
  std::vector<double> injections;  // a_k, computed here independently of the library
  double max_excess = 0.0;       // max(0, max over cuts of |a(S)| - C(delta S))
  double min_ratio = 0.0;        // min over cuts with a(S) != 0 of C(delta S) / |a(S)|; +inf if none
  std::size_t cuts_examined = 0;
};

// All 2^(N-1) - 1 cuts (S and its complement are the same cut). At most one infinite bus.
// A cut with |a(S)| <= zero_imbalance is treated as balanced (left out of min_ratio).
[[nodiscard]] BruteForceCuts bruteForceCuts(const Network& network, const Injections& inputs,
                                            double zero_imbalance = 1e-12);

// Sum of a_k over the buses, and C of the lines with exactly one end in them.
[[nodiscard]] double cutImbalance(const std::vector<double>& a, const std::vector<BusIndex>& buses);
[[nodiscard]] double cutCapacity(const Network& network, const std::vector<BusIndex>& buses);
// Lines with exactly one end in the buses, in line order.
[[nodiscard]] std::vector<LineIndex> crossingLines(const Network& network, const std::vector<BusIndex>& buses);

}  // namespace cedplan::testing
