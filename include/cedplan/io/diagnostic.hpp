#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace cedplan {

// One input problem, located in its file. Formats as
//   file:line:column: error: <what> (key '<key>'): <expected>
// or, for a problem the loader was told to accept (--allow-outside-range), `warning:`.
struct Diagnostic {
  enum class Severity { Error, Warning };
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  std::string what;
  std::string key;       // offending key (dotted path allowed), may be empty
  std::string expected;  // the rule that was broken
  Severity severity = Severity::Error;

  [[nodiscard]] std::string format() const;
};

// Thrown at the I/O boundary when an input file is invalid; carries every problem found.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace cedplan
