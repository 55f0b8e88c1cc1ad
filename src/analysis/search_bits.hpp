#pragma once
// Private: fixed-size line bitsets for the scalable key-line searches (search_*.cpp).
#include <bit>
#include <cstdint>
#include <vector>

#include "cedplan/model/key_line_set.hpp"

namespace cedplan::search {

// A set of lines, one bit per line (bit l of word l / 64), like KeyLineSet but with the
// word-parallel operations the searches need.
class LineBits {
 public:
  LineBits() = default;
  explicit LineBits(std::size_t num_lines) : num_lines_(num_lines), words_((num_lines + 63) / 64, 0) {}
  static LineBits all(std::size_t num_lines) {
    LineBits b(num_lines);
    for (std::size_t l = 0; l < num_lines; ++l) b.set(l);
    return b;
  }
  static LineBits of(const KeyLineSet& key) {
    LineBits b(key.numLines());
    b.words_ = key.words();
    return b;
  }

  [[nodiscard]] std::size_t numLines() const { return num_lines_; }
  [[nodiscard]] bool test(std::size_t l) const { return (words_[l / 64] >> (l % 64)) & 1U; }
  void set(std::size_t l) { words_[l / 64] |= std::uint64_t{1} << (l % 64); }
  void reset(std::size_t l) { words_[l / 64] &= ~(std::uint64_t{1} << (l % 64)); }
  [[nodiscard]] std::size_t count() const {
    std::size_t n = 0;
    for (const std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
  [[nodiscard]] bool none() const {
    for (const std::uint64_t w : words_)
      if (w != 0) return false;
    return true;
  }
  [[nodiscard]] bool intersects(const LineBits& o) const {
    for (std::size_t i = 0; i < words_.size(); ++i)
      if ((words_[i] & o.words_[i]) != 0) return true;
    return false;
  }
  // |this \ o| without materializing it.
  [[nodiscard]] std::size_t countWithout(const LineBits& o) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < words_.size(); ++i)
      n += static_cast<std::size_t>(std::popcount(words_[i] & ~o.words_[i]));
    return n;
  }
  // (this \ removed) meets o, without materializing the difference.
  [[nodiscard]] bool intersectsWithout(const LineBits& removed, const LineBits& o) const {
    for (std::size_t i = 0; i < words_.size(); ++i)
      if ((words_[i] & ~removed.words_[i] & o.words_[i]) != 0) return true;
    return false;
  }
  // this |= a \ removed.
  void orWithout(const LineBits& a, const LineBits& removed) {
    for (std::size_t i = 0; i < words_.size(); ++i) words_[i] |= a.words_[i] & ~removed.words_[i];
  }
  // f(l) for every line in the set, in increasing order.
  template <class F>
  void forEach(F&& f) const {
    for (std::size_t i = 0; i < words_.size(); ++i)
      for (std::uint64_t w = words_[i]; w != 0; w &= w - 1) f(64 * i + static_cast<std::size_t>(std::countr_zero(w)));
  }
  LineBits& operator|=(const LineBits& o) {
    for (std::size_t i = 0; i < words_.size(); ++i) words_[i] |= o.words_[i];
    return *this;
  }
  [[nodiscard]] LineBits without(const LineBits& o) const {
    LineBits r = *this;
    for (std::size_t i = 0; i < words_.size(); ++i) r.words_[i] &= ~o.words_[i];
    return r;
  }
  [[nodiscard]] LineBits complement() const { return all(num_lines_).without(*this); }
  [[nodiscard]] std::vector<std::size_t> indices() const {
    std::vector<std::size_t> out;
    forEach([&](std::size_t l) { out.push_back(l); });
    return out;
  }
  [[nodiscard]] KeyLineSet toKeySet() const {
    KeyLineSet key(num_lines_);
    for (const std::size_t l : indices()) key.insert(LineIndex{l});
    return key;
  }
  [[nodiscard]] std::size_t bytes() const { return sizeof(*this) + words_.size() * sizeof(std::uint64_t); }
  [[nodiscard]] const std::vector<std::uint64_t>& words() const { return words_; }
  bool operator==(const LineBits&) const = default;

 private:
  std::size_t num_lines_ = 0;
  std::vector<std::uint64_t> words_;
};

}  // namespace cedplan::search

namespace cedplan::search {

// Size first, then the set holding the smallest line of the symmetric difference (the
// order of Procedure 5.2's output in key_line_search.cpp).
[[nodiscard]] inline bool bySizeThenLines(const LineBits& a, const LineBits& b) {
  const std::size_t size_a = a.count();
  const std::size_t size_b = b.count();
  if (size_a != size_b) return size_a < size_b;
  for (std::size_t i = 0; i < a.words().size(); ++i) {
    const std::uint64_t diff = a.words()[i] ^ b.words()[i];
    if (diff != 0) return (a.words()[i] & (diff & (~diff + 1))) != 0;
  }
  return false;
}

}  // namespace cedplan::search
