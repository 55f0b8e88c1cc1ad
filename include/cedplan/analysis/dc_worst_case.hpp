#pragma once
// The DC (linearized) power flow of a network and, per line, its exact worst case over the
// balanced injection box: s_k = P_G,k - P_L,k in [pg_min - pl_max, pg_max], sum s = 0 (with an
// infinite bus its injection is free: it is the slack). The maximum of PTDF_l . s over that set
// is a fractional knapsack: sort the PTDF row, one bus fractional (docs/audit.md §2). A screen,
// not a bound on the nonlinear flow (sin θ ≠ θ, loops).
#include <optional>
#include <vector>

#include "cedplan/model/ids.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan {

// Power transfer distribution factors with weights C = B*V_from*V_to: flow of line l for
// balanced net injections s is sum_k at(l, k) * s_k (the slack's column is 0). The slack is the
// infinite bus when there is one (all infinite buses together), else bus 0.
class Ptdf {
 public:
  Ptdf() = default;
  Ptdf(std::size_t lines, std::size_t buses) : lines_(lines), buses_(buses), values_(lines * buses, 0.0) {}
  [[nodiscard]] std::size_t numLines() const { return lines_; }
  [[nodiscard]] std::size_t numBuses() const { return buses_; }
  [[nodiscard]] double at(std::size_t line, std::size_t bus) const { return values_[line * buses_ + bus]; }
  double& at(std::size_t line, std::size_t bus) { return values_[line * buses_ + bus]; }

 private:
  std::size_t lines_ = 0;
  std::size_t buses_ = 0;
  std::vector<double> values_;  // row-major, one row per line
};

// The PTDF of a network, by a sparse LU of the reduced weighted Laplacian (Eigen). nullopt when
// the network is not connected (or a line has no positive capacity): no DC flow exists.
[[nodiscard]] std::optional<Ptdf> computePtdf(const Network& network);

// Net injection box of one bus: [pg_min - pl_max, pg_max]; nullopt at an infinite bus.
struct InjectionBox {
  double min = 0.0;
  double max = 0.0;
};
[[nodiscard]] std::optional<InjectionBox> injectionBox(const Bus& bus);

// A range point with net injections s (P_Ref = clamp(s, pg_min, pg_max), P0_L = P_Ref - s;
// 0 and 0 at an infinite bus). Precondition: s_k inside the bus's injection box.
[[nodiscard]] Injections inputsForInjections(const Network& network, const std::vector<double>& s);

// One line's DC flow extremes over the balanced box, each with the point attaining it.
struct DcLineWorstCase {
  double max_flow = 0.0;  // from -> to, p.u.
  double min_flow = 0.0;
  std::vector<double> max_injections;  // s per bus at the maximum (infinite bus: the slack's share)
  std::vector<double> min_injections;
};

struct DcWorstCase {
  bool feasible = false;  // connected, and (without an infinite bus) sum smin <= 0 <= sum smax
  std::vector<DcLineWorstCase> lines;  // per line, empty when not feasible
};

// Exact max/min of the DC flow of every line over the balanced injection box, O(N log N) a line.
[[nodiscard]] DcWorstCase dcWorstCase(const Network& network, const Ptdf& ptdf);
[[nodiscard]] DcWorstCase dcWorstCase(const Network& network);

// The maximum of sum_k c_k s_k over the balanced box (sum s = 0 unless `free_slack`), and a
// maximizer; the closed form above. Buses with no box (infinite) must have c = 0 and are left at
// 0 (`free_slack`: an infinite bus exists and takes -sum s). nullopt when the balanced box is empty.
struct BoxMaximum {
  double value = 0.0;
  std::vector<double> s;
};
[[nodiscard]] std::optional<BoxMaximum> maximizeOverBalancedBox(const Network& network, const std::vector<double>& c);

}  // namespace cedplan
