#include "cedplan/io/diagnostic.hpp"

#include <string>
#include <utility>

#include "cedplan/model/printable_text.hpp"

namespace cedplan {

namespace {

// The format promises `(key '<key>')` with no quote inside: escape quotes, and (as in every
// part of the line) control characters and bidirectional overrides, so that hostile input can
// neither break the message's shape nor forge a line on the terminal.
std::string quotedSafe(const std::string& text) {
  std::string out;
  for (const char c : escapeUnprintable(text)) out += c == '\'' ? std::string("\\x27") : std::string(1, c);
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
  return escapeUnprintable(file) + ':' + std::to_string(line) + ':' + std::to_string(column) +
         (severity == Severity::Warning ? ": warning: " : ": error: ") + escapeUnprintable(what) + " (key '" +
         quotedSafe(key) + "'): " + escapeUnprintable(expected);
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(joinMessages(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace cedplan
