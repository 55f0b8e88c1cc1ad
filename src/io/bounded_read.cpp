#include "cedplan/io/bounded_read.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>
#include <vector>

namespace cedplan {

namespace {
std::string tooLarge(std::size_t max_bytes) {
  return "file too large (more than " + std::to_string(max_bytes) + " bytes; --max-input-size raises the limit)";
}
}  // namespace

BoundedRead readFileBounded(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return {std::nullopt, "cannot read the file: no such file"};
  if (std::filesystem::is_directory(status)) return {std::nullopt, "cannot read the file: it is a directory"};
  if (std::filesystem::is_regular_file(status)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_bytes) return {std::nullopt, tooLarge(max_bytes)};
  }
  std::ifstream input(path, std::ios::binary);
  if (!input) return {std::nullopt, std::string("cannot read the file: ") + std::strerror(errno)};
  std::string text;
  std::vector<char> buffer(1 << 16);
  while (input && text.size() <= max_bytes) {
    input.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    text.append(buffer.data(), static_cast<std::size_t>(input.gcount()));
  }
  if (input.bad()) return {std::nullopt, "cannot read the file: I/O error"};
  if (text.size() > max_bytes) return {std::nullopt, tooLarge(max_bytes)};  // a pipe or a device
  return {std::move(text), ""};
}

}  // namespace cedplan
