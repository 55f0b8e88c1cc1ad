#include "cedplan/report/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace cedplan {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, int error) {
  throw OutputFileError("cannot write " + path.string() + ": " + std::strerror(error));
}

[[noreturn]] void fail(const fs::path& path, const std::string& reason) {
  throw OutputFileError("cannot write " + path.string() + ": " + reason);
}

// Closes the descriptor on every path out; close() is checked by whoever can report it.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  // 0, or the errno of a failed close.
  [[nodiscard]] int close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// 0, or the errno of the write that failed (short writes are continued, EINTR retried).
int writeAll(int fd, const std::string& text) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    written += static_cast<std::size_t>(n);
  }
  return 0;
}

// The mode a file created by open(path, ..., 0666) would get: 0666 without the umask bits.
mode_t newFileMode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// A device, FIFO or other special file stays what it is: the text is written into it.
// Returns false when the path turned out to be a regular file after all (then replace it).
bool writeInPlace(const fs::path& path, const std::string& text, bool follow) {
  const int flags = O_WRONLY | O_NOCTTY | O_CLOEXEC | (follow ? 0 : O_NOFOLLOW);
  Descriptor fd(::open(path.c_str(), flags));
  if (fd.get() < 0) fail(path, errno);
  struct stat opened {};
  if (::fstat(fd.get(), &opened) != 0) fail(path, errno);
  if (S_ISREG(opened.st_mode)) return false;  // replaced by a regular file since we looked
  if (const int error = writeAll(fd.get(), text)) fail(path, error);
  if (const int error = fd.close()) fail(path, error);
  return true;
}

// Writes `text` to a new file in `target`'s folder, then renames it over `target`.
void replaceAtomically(const fs::path& target, const std::string& text, mode_t mode, const fs::path& shown) {
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string name = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> temp_name(name.begin(), name.end());
  temp_name.push_back('\0');
  // mkostemp creates the file with O_CREAT | O_EXCL under a random name: an existing file or
  // symlink of that name is never opened, let alone followed.
  Descriptor fd(::mkostemp(temp_name.data(), O_CLOEXEC));
  if (fd.get() < 0) fail(shown, errno);
  const std::string temp(temp_name.data());
  const auto give_up = [&](int error) {
    ::unlink(temp.c_str());
    fail(shown, error);
  };
  if (::fchmod(fd.get(), mode) != 0) give_up(errno);
  if (const int error = writeAll(fd.get(), text)) give_up(error);
  if (::fsync(fd.get()) != 0) give_up(errno);
  if (const int error = fd.close()) give_up(error);
  if (::rename(temp.c_str(), target.c_str()) != 0) give_up(errno);
  // Best effort: the rename itself reaches the disk with the folder.
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

void writeFileAtomically(const fs::path& path, const std::string& text) {
  if (path.empty()) fail(path, "empty path");
  struct stat link {};
  if (::lstat(path.c_str(), &link) != 0) {
    if (errno != ENOENT) fail(path, errno);
    replaceAtomically(path, text, newFileMode(), path);
    return;
  }
  if (S_ISDIR(link.st_mode)) fail(path, EISDIR);
  if (S_ISREG(link.st_mode)) {
    replaceAtomically(path, text, link.st_mode & 07777, path);
    return;
  }
  if (!S_ISLNK(link.st_mode)) {
    if (!writeInPlace(path, text, false)) replaceAtomically(path, text, newFileMode(), path);
    return;
  }
  // A symlink: what it points to decides.
  struct stat target {};
  if (::stat(path.c_str(), &target) != 0) {
    if (errno == ENOENT) fail(path, "a symbolic link to a file that does not exist");
    fail(path, errno);
  }
  if (S_ISDIR(target.st_mode)) fail(path, EISDIR);
  if (!S_ISREG(target.st_mode) && writeInPlace(path, text, true)) return;
  std::error_code ec;
  const fs::path resolved = fs::canonical(path, ec);
  if (ec) fail(path, ec.message());
  replaceAtomically(resolved, text, target.st_mode & 07777, path);
}

}  // namespace cedplan
