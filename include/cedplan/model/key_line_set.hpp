#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "cedplan/model/ids.hpp"

namespace cedplan {

// A set of key lines E_Key (Definition 5.2) as a bitset over the network's lines.
class KeyLineSet {
 public:
  KeyLineSet() = default;
  explicit KeyLineSet(std::size_t num_lines);
  static KeyLineSet all(std::size_t num_lines);

  [[nodiscard]] std::size_t numLines() const { return num_lines_; }
  [[nodiscard]] bool contains(LineIndex l) const;
  void insert(LineIndex l);
  void erase(LineIndex l);
  [[nodiscard]] std::size_t size() const;  // number of key lines
  [[nodiscard]] bool empty() const { return size() == 0; }
  [[nodiscard]] std::vector<LineIndex> lines() const;  // in line order
  [[nodiscard]] bool isSubsetOf(const KeyLineSet& other) const;
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }

  bool operator==(const KeyLineSet&) const = default;

 private:
  std::size_t num_lines_ = 0;
  std::vector<std::uint64_t> words_;
};

}  // namespace cedplan

template <>
struct std::hash<cedplan::KeyLineSet> {
  std::size_t operator()(const cedplan::KeyLineSet& s) const noexcept;
};
