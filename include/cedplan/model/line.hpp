#pragma once
#include <string>

#include "cedplan/model/ids.hpp"

namespace cedplan {

// A lossless line (eq. 2) with its given positive direction from -> to.
struct Line {
  std::string id;             // user-facing id, default "<from>-<to>"
  BusIndex from;
  BusIndex to;
  double susceptance = 0.0;   // B > 0, p.u.
  double pmax = 0.0;          // transfer limit, 0 < pmax < B*V_from*V_to (Lemma 3.4)
  double conductance = 0.0;   // G >= 0, used by lossy simulation only
};

}  // namespace cedplan
