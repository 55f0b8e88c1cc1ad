#include "cedplan/analysis/bound_method.hpp"

namespace cedplan {

const char* toString(BoundMethod method) {
  switch (method) {
    case BoundMethod::Faithful: return "faithful";
    case BoundMethod::Tightened: return "tightened";
    case BoundMethod::Lp: return "lp";
  }
  return "faithful";
}

std::optional<BoundMethod> parseBoundMethod(std::string_view text) {
  if (text == "faithful") return BoundMethod::Faithful;
  if (text == "tightened") return BoundMethod::Tightened;
  if (text == "lp") return BoundMethod::Lp;
  return std::nullopt;
}

}  // namespace cedplan
