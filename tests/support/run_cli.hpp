#pragma once
// Run the built cedplan binary and capture its exit code, stdout and stderr.
#include <cstdint>
#include <optional>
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

// How the child is set up, for the output-safety tests (nothing here touches /dev).
struct CliChildSetup {
  // Open this file (write-only, not created) as the child's stdout instead of capturing it,
  // e.g. "/dev/full"; CliResult::out is then empty.
  std::optional<std::string> stdout_path;
  // RLIMIT_FSIZE of the child, with SIGXFSZ ignored: writing past it fails with EFBIG, the way
  // a full disk fails with ENOSPC.
  std::optional<std::uint64_t> max_file_size;
  // RLIMIT_AS of the child: thread stacks beyond it cannot be mapped, so starting threads fails
  // the way it does under a process limit (which root does not have).
  std::optional<std::uint64_t> max_address_space;
  // Run the child as this user id (and group id), e.g. 65534 (nobody), so that a test run by
  // root can meet a folder it may not write to; needs root.
  std::optional<unsigned> user;
};

[[nodiscard]] CliResult runCli(const std::vector<std::string>& args, const CliChildSetup& setup);

}  // namespace cedplan::testing
