#pragma once
// Text from input files reaches terminals, HTML pages and written files. Control characters
// (C0, DEL, C1) and the Unicode bidirectional controls ("Trojan Source": U+202A-U+202E,
// U+2066-U+2069, U+200E, U+200F, U+061C) and line/paragraph separators could forge output
// there (clear a terminal, print a fake verdict on a new line, reorder an id). The loaders
// refuse them in names and ids; everything that echoes input text escapes them.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace cedplan {

// Length of the UTF-8 sequence starting at text[i], or 0 if it is not well-formed (RFC 3629:
// overlong forms, surrogates and code points above U+10FFFF are rejected).
[[nodiscard]] std::size_t utf8SequenceLength(std::string_view text, std::size_t i);

// The code point of the well-formed sequence of `length` bytes at text[i].
[[nodiscard]] char32_t utf8CodePoint(std::string_view text, std::size_t i, std::size_t length);

// True for the code points described above (tab and newline included: names are one line).
[[nodiscard]] bool isUnprintable(char32_t code);

struct UnprintableAt {
  std::size_t offset = 0;  // byte offset in the text
  char32_t code = 0;
};

// The first unprintable code point of `text` (ill-formed UTF-8 bytes are not reported here).
[[nodiscard]] std::optional<UnprintableAt> firstUnprintable(std::string_view text);

// "U+001B" for messages.
[[nodiscard]] std::string codePointName(char32_t code);

// `text` with every unprintable code point written as \u001b (\U0001xxxx never occurs: all are
// in the BMP) and every ill-formed byte as \xff: safe to print on a terminal or a page.
[[nodiscard]] std::string escapeUnprintable(std::string_view text);

}  // namespace cedplan
