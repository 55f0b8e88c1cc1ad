#pragma once
// Scratch files for tests: a per-process temporary path, a folder removed at the end of a test
// case, and reading or writing a whole file as bytes.
#include <filesystem>
#include <string>

namespace cedplan::testing {

// temp_directory_path()/cedplan-PREFIX-PID-NAME: one name per test file and process.
[[nodiscard]] std::string scratchPath(const std::string& prefix, const std::string& name);

// The whole file as bytes ("" when it cannot be read).
[[nodiscard]] std::string readFileBytes(const std::string& path);

// Writes `text` to `path` as bytes; REQUIREs that it worked.
void writeFileBytes(const std::string& path, const std::string& text);

// A fresh folder under the temporary directory, removed with everything in it on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  // Writes `text` to NAME in the folder and returns its path.
  [[nodiscard]] std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace cedplan::testing
