#pragma once
// Run the built cedplan binary and capture its exit code, stdout and stderr.
#include <string>
#include <vector>

namespace cedplan::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Arguments are passed without a shell (no quoting issues); stdin is /dev/null.
[[nodiscard]] CliResult runCli(const std::vector<std::string>& args);

}  // namespace cedplan::testing
