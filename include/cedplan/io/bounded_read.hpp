#pragma once
// Reading a whole input file with a size limit (--max-input-size, InputLimits::max_bytes): at
// most one byte past the limit is read, so a FIFO or a device such as /dev/zero is refused with
// a message instead of being read until memory runs out.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace cedplan {

struct BoundedRead {
  std::optional<std::string> text;  // the bytes, when the file was read
  std::string problem;              // else why not: "cannot read the file: ...", "file too large ..."
};

[[nodiscard]] BoundedRead readFileBounded(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace cedplan
