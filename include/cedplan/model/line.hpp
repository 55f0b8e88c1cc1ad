#pragma once
#include <array>
#include <string>

#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/ids.hpp"

namespace cedplan {

// Where a line's pmax is judged in simulation (docs/limits.md): at both ends (the thermal
// reading, the default), or only at the from or the to end. Lossless lines carry the same |P|
// at both ends, so it matters only when the line has a conductance.
enum class LimitAt { Both, From, To };

template <>
struct EnumNames<LimitAt> {
  static constexpr std::array<EnumName<LimitAt>, 3> entries{
      {{LimitAt::Both, "both"}, {LimitAt::From, "from"}, {LimitAt::To, "to"}}};
};

// A lossless line (eq. 2) with its given positive direction from -> to.
struct Line {
  std::string id;             // user-facing id, default "<from>-<to>"
  BusIndex from;
  BusIndex to;
  double susceptance = 0.0;   // B > 0, p.u.
  double pmax = 0.0;          // transfer limit, 0 < pmax < B*V_from*V_to (Lemma 3.4)
  double conductance = 0.0;   // G >= 0, used by lossy simulation only
  LimitAt limit_at = LimitAt::Both;  // the end(s) where simulation judges pmax
};

// The |P| judged against pmax, from the two ends' |P(from,to)| and |P(to,from)|.
[[nodiscard]] constexpr double judgedFlow(LimitAt limit_at, double abs_from, double abs_to) {
  switch (limit_at) {
    case LimitAt::From: return abs_from;
    case LimitAt::To: return abs_to;
    case LimitAt::Both: break;
  }
  return abs_from > abs_to ? abs_from : abs_to;
}

}  // namespace cedplan
