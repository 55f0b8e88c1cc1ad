#pragma once
// Writing an output file named by the user (`-o`, `--html`, `generate -o DIR`).
//
// A regular file (or a path that does not exist yet) is replaced atomically: the text goes to a
// fresh temporary file in the same folder, created exclusively under a random name (so a
// symlink planted there is never followed), flushed to disk, and renamed over the path; a
// reader sees the old file or the new one, never half of it. A symlink to a regular file
// replaces the file it points to and keeps the link. Anything else that exists at the path
// (a device such as /dev/null, a FIFO, a symlink to one) is not replaced: it is opened and
// written in place. A folder at the path is refused.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace cedplan {

// The output could not be written: the message names the path the user gave (never the
// temporary file) and the system's reason. A problem of the user's path, not of cedplan.
class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws OutputFileError (nothing is left behind: a temporary file is removed).
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace cedplan
