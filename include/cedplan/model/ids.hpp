#pragma once
// Strong index types: a bus index can never be passed where a line index is expected,
// and neither can be confused with a user-facing bus id (a string).
#include <compare>
#include <cstddef>
#include <functional>

namespace cedplan {

template <class Tag>
class Index {
 public:
  constexpr Index() = default;
  constexpr explicit Index(std::size_t value) : value_(value) {}
  [[nodiscard]] constexpr std::size_t value() const { return value_; }
  constexpr auto operator<=>(const Index&) const = default;

 private:
  std::size_t value_ = 0;
};

using BusIndex = Index<struct BusTag>;    // position of a bus in Network::buses()
using LineIndex = Index<struct LineTag>;  // position of a line in Network::lines()

}  // namespace cedplan

template <class Tag>
struct std::hash<cedplan::Index<Tag>> {
  std::size_t operator()(cedplan::Index<Tag> i) const noexcept { return std::hash<std::size_t>{}(i.value()); }
};
