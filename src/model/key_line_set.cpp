#include "cedplan/model/key_line_set.hpp"

#include <bit>

namespace cedplan {

namespace {
constexpr std::size_t kBits = 64;
}

KeyLineSet::KeyLineSet(std::size_t num_lines)
    : num_lines_(num_lines), words_((num_lines + kBits - 1) / kBits, 0) {}

KeyLineSet KeyLineSet::all(std::size_t num_lines) {
  KeyLineSet set(num_lines);
  for (std::size_t l = 0; l < num_lines; ++l) set.insert(LineIndex{l});
  return set;
}

bool KeyLineSet::contains(LineIndex l) const {
  return (words_[l.value() / kBits] >> (l.value() % kBits)) & 1U;
}

void KeyLineSet::insert(LineIndex l) { words_[l.value() / kBits] |= std::uint64_t{1} << (l.value() % kBits); }

void KeyLineSet::erase(LineIndex l) { words_[l.value() / kBits] &= ~(std::uint64_t{1} << (l.value() % kBits)); }

std::size_t KeyLineSet::size() const {
  std::size_t n = 0;
  for (const std::uint64_t w : words_) n += static_cast<std::size_t>(std::popcount(w));
  return n;
}

std::vector<LineIndex> KeyLineSet::lines() const {
  std::vector<LineIndex> out;
  for (std::size_t l = 0; l < num_lines_; ++l)
    if (contains(LineIndex{l})) out.push_back(LineIndex{l});
  return out;
}

bool KeyLineSet::isSubsetOf(const KeyLineSet& other) const {
  for (std::size_t i = 0; i < words_.size(); ++i)
    if ((words_[i] & ~other.words_[i]) != 0) return false;
  return true;
}

}  // namespace cedplan

std::size_t std::hash<cedplan::KeyLineSet>::operator()(const cedplan::KeyLineSet& s) const noexcept {
  std::size_t h = std::hash<std::size_t>{}(s.numLines());
  for (const std::uint64_t w : s.words()) h ^= std::hash<std::uint64_t>{}(w) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}
