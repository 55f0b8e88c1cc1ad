#include "io/text_checks.hpp"

#include <cstdint>
#include <string>

#include "io/input_limits.hpp"

namespace cedplan::io::detail {

namespace {

bool isDisallowedControl(std::uint8_t c) { return (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F; }

}  // namespace

LocatedProblem fileTooLarge(std::size_t size, std::size_t max_bytes) {
  return {{0, 0}, "file too large (" + std::to_string(size) + " bytes)", "",
          "at most " + std::to_string(max_bytes) + " bytes (the input size limit; raise it with --max-input-size)"};
}

std::optional<LocatedProblem> checkText(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes) return fileTooLarge(text.size(), max_bytes);
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return LocatedProblem{{0, 0}, "the file is empty", "", "a network description (SPEC §10) starting with 'cedplan: 1'"};

  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<std::uint8_t>(text[i]);
    if (isDisallowedControl(c))
      return LocatedProblem{{line, column}, "binary data (control byte 0x" + std::string(1, "0123456789abcdef"[c >> 4]) +
                                                std::string(1, "0123456789abcdef"[c & 0xF]) + ")",
                            "", "a UTF-8 YAML text file"};
    const std::size_t length = utf8SequenceLength(text, i);
    if (length == 0)
      return LocatedProblem{{line, column}, "invalid UTF-8 byte sequence", "", "a UTF-8 YAML text file"};
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += length;
  }
  return std::nullopt;
}

}  // namespace cedplan::io::detail
