#pragma once
#include <vector>

#include "cedplan/model/network.hpp"
#include "cedplan/model/scenario.hpp"

namespace cedplan::detail {

struct AgreementInjections {
  double delta_omega_com = 0.0;  // eq. (14), rad/s; 0 with an infinite bus
  std::vector<double> a;         // a_k per bus, p.u., sum 0
};

// Whether checkCuts can give a meaningful answer: one finite P_Ref and P0_L per bus (values at
// infinite buses are ignored), every line capacity finite and >= 0, and, without an infinite bus,
// every D_k finite and >= 0 with sum D > 0.
[[nodiscard]] bool cutInputsUsable(const Network& network, const Injections& inputs);

// Frequency-agreement injections a_k = P_Ref,k - P0_L,k - D_k dw_COM (SPEC §4). With an infinite
// bus dw_COM = 0 and the first infinite bus absorbs the whole imbalance (any further infinite bus
// gets 0; the cut graph merges them into one grid node). Precondition: cutInputsUsable().
[[nodiscard]] AgreementInjections agreementInjections(const Network& network, const Injections& inputs);

}  // namespace cedplan::detail
