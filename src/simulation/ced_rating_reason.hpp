#pragma once
// The sentences that explain a CED rating choice (private to ced_rating*.cpp).
#include <cstddef>
#include <string>
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/simulation/ced_rating.hpp"
#include "cedplan/model/bounded_gain.hpp"

namespace cedplan::rating_detail {

// A power in p.u. to 4 significant digits, as in every rating message.
[[nodiscard]] std::string formatPower(double x);

// "bus 2 would need P_G = 2.098 > pg_max = 2 at point 'p'" for each of `entries` out of rating in
// `report`, joined by " and " (empty when all are within rating).
[[nodiscard]] std::string violations(const Network& network, const CedDutyReport& report,
                                     const std::vector<std::size_t>& entries);

// Everything a choice's reason states.
struct ChoiceFacts {
  const CedDuty& duty;          // under the chosen configuration
  const CedControl& ced;        // the chosen epsilon and gamma_max
  double design_epsilon = 0.2;  // what the design had
  double gamma_required = 1.0;  // Definition 6.7 bound
  double gamma_margin = 1.0;
  double epsilon_low = 0.01;  // the range of epsilons tried
  double epsilon_high = 0.2;
  std::string violation_at_design;  // violations() under the design epsilon, if it was searched
  bool symmetric = false;           // the epsilon is shared by both CED ends of the line
  std::string partner_violation;    // violations() of the other end under the chosen epsilon
};

[[nodiscard]] std::string choiceReason(const Network& network, const ChoiceFacts& facts);

}  // namespace cedplan::rating_detail
