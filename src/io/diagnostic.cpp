#include "cedplan/io/diagnostic.hpp"

#include <string>
#include <utility>

namespace cedplan {

namespace {

// The format promises `(key '<key>')` with no quote inside: escape quotes and control
// characters so that a hostile key cannot break the message's shape.
std::string quotedSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\'' || byte < 0x20 || byte == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out;
}

std::string joinMessages(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.format();
  }
  return text.empty() ? std::string("invalid input") : text;
}

}  // namespace

std::string Diagnostic::format() const {
  return file + ':' + std::to_string(line) + ':' + std::to_string(column) + ": error: " + what + " (key '" +
         quotedSafe(key) + "'): " + expected;
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(joinMessages(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace cedplan
