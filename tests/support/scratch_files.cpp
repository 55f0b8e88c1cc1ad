#include "support/scratch_files.hpp"

#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

namespace cedplan::testing {

std::string scratchPath(const std::string& prefix, const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("cedplan-" + prefix + "-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFileBytes(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

ScratchDir::ScratchDir(const std::string& prefix) {
  static std::atomic<int> counter{0};
  path_ = scratchPath(prefix, std::to_string(++counter));
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string ScratchDir::write(const std::string& name, const std::string& text) const {
  const std::string file = *this / name;
  writeFileBytes(file, text);
  return file;
}

}  // namespace cedplan::testing
