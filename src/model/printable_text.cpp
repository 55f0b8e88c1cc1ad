#include "cedplan/model/printable_text.hpp"

#include <cstdint>

namespace cedplan {

namespace {
constexpr char kHex[] = "0123456789abcdef";

std::string hex4(char32_t code) {
  std::string out;
  for (int shift = 12; shift >= 0; shift -= 4) out += kHex[(code >> shift) & 0xF];
  return out;
}
}  // namespace

std::size_t utf8SequenceLength(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  const std::uint8_t lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  std::uint32_t code = 0;
  if ((lead & 0xE0) == 0xC0) {
    length = 2;
    code = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3;
    code = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4;
    code = lead & 0x07;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  constexpr std::uint32_t kMinimum[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < kMinimum[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

char32_t utf8CodePoint(std::string_view text, std::size_t i, std::size_t length) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(text[k]); };
  if (length == 1) return byte(i);
  constexpr std::uint8_t kLeadMask[] = {0, 0, 0x1F, 0x0F, 0x07};
  char32_t code = byte(i) & kLeadMask[length];
  for (std::size_t k = 1; k < length; ++k) code = (code << 6) | (byte(i + k) & 0x3F);
  return code;
}

bool isUnprintable(char32_t code) {
  if (code < 0x20 || code == 0x7F || (code >= 0x80 && code <= 0x9F)) return true;  // C0, DEL, C1
  if (code == 0x061C || code == 0x200E || code == 0x200F) return true;             // ALM, LRM, RLM
  if (code >= 0x202A && code <= 0x202E) return true;                                // embeddings, overrides
  if (code >= 0x2066 && code <= 0x2069) return true;                                // isolates
  return code == 0x2028 || code == 0x2029;                                          // line, paragraph separator
}

std::optional<UnprintableAt> firstUnprintable(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceLength(text, i);
    if (length == 0) {
      ++i;
      continue;
    }
    const char32_t code = utf8CodePoint(text, i, length);
    if (isUnprintable(code)) return UnprintableAt{i, code};
    i += length;
  }
  return std::nullopt;
}

std::string codePointName(char32_t code) { return "U+" + [&] {
  std::string h = hex4(code);
  for (char& c : h) c = static_cast<char>(c >= 'a' ? c - 'a' + 'A' : c);
  return h;
}(); }

std::string escapeUnprintable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8SequenceLength(text, i);
    if (length == 0) {
      const auto byte = static_cast<std::uint8_t>(text[i]);
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
      ++i;
      continue;
    }
    const char32_t code = utf8CodePoint(text, i, length);
    if (isUnprintable(code)) {
      out += "\\u" + hex4(code);
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  return out;
}

}  // namespace cedplan
