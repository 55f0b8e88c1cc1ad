#pragma once
#include "cedplan/model/enum_names.hpp"
#include <optional>
#include <string_view>

namespace cedplan {

// How line flows are bounded for a key line set (SPEC §5).
enum class BoundMethod {
  Faithful,   // Procedure 5.1 exactly as in the dissertation (reproduces Tables 5.2/5.3)
  Tightened,  // key line half-edges use min(pmax, recursive value): valid, monotone
  Lp,         // exact optimum of the flow relaxation (CLP): never looser, monotone
  Kvl,        // lp plus the angle law (KVL round every cycle, the sine hull): never looser than lp
};

template <>
struct EnumNames<BoundMethod> {
  static constexpr std::array<EnumName<BoundMethod>, 4> entries{{{BoundMethod::Faithful, "faithful"}, {BoundMethod::Tightened, "tightened"}, {BoundMethod::Lp, "lp"}, {BoundMethod::Kvl, "kvl"}}};
};

}  // namespace cedplan
