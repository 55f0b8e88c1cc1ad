// Output and resource safety (issue 15): `-o` never replaces a device, FIFO or symlink and never
// follows a symlink planted at a temporary name; output path problems are the user's (exit 2,
// the real path and the system's reason); a failed write to stdout is an error, not exit 0.
// Device nodes and FIFOs are made inside a ScratchDir; /dev/full is only opened as a stdout.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

namespace {

namespace fs = std::filesystem;
using cedplan::testing::CliChildSetup;
using cedplan::testing::CliResult;
using cedplan::testing::readFileBytes;
using cedplan::testing::runCli;
using cedplan::testing::ScratchDir;
using cedplan::testing::sourcePath;
using cedplan::testing::writeFileBytes;

std::string network() { return sourcePath("examples/six_bus_radial.yaml"); }

// Files of the folder other than `expected` (a temporary file left behind shows up here).
std::size_t entriesIn(const ScratchDir& dir) {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path())) ++count;
  return count;
}

bool isCharacterDevice(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
}

}  // namespace

TEST_CASE("output safety: -o onto a device node writes into it and leaves it a device", "[cli][output]") {
  const ScratchDir dir("out-device");
  const std::string device = dir / "null";
  REQUIRE(::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0);  // what /dev/null is
  const CliResult r = runCli({"bounds", network(), "-o", device});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(isCharacterDevice(device));
  CHECK(entriesIn(dir) == 1);
}

TEST_CASE("output safety: -o onto a FIFO writes the document into it", "[cli][output]") {
  const ScratchDir dir("out-fifo");
  const std::string fifo = dir / "pipe";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const int reader = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);  // a reader, so the writer's open returns
  REQUIRE(reader >= 0);
  const CliResult r = runCli({"bounds", network(), "-o", fifo});
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = ::read(reader, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(reader);
  INFO(r.err);
  CHECK(r.exit_code == 0);
  struct stat st {};
  REQUIRE(::lstat(fifo.c_str(), &st) == 0);
  CHECK(S_ISFIFO(st.st_mode));
  CHECK(nlohmann::json::parse(text, nullptr, false).contains("lines"));
}

TEST_CASE("output safety: -o through a symlink replaces the file it points to and keeps the link",
          "[cli][output]") {
  const ScratchDir dir("out-symlink");
  const std::string real = dir.write("real.json", "old\n");
  const std::string link = dir / "link.json";
  fs::create_symlink(real, link);
  const CliResult r = runCli({"bounds", network(), "-o", link});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(fs::is_symlink(link));
  CHECK(nlohmann::json::parse(readFileBytes(real), nullptr, false).contains("lines"));
  CHECK(entriesIn(dir) == 2);

  // A symlink to a device: written in place, the device stays.
  const std::string device = dir / "null";
  REQUIRE(::mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0);
  const std::string device_link = dir / "to-null.json";
  fs::create_symlink(device, device_link);
  const CliResult d = runCli({"bounds", network(), "-o", device_link});
  INFO(d.err);
  CHECK(d.exit_code == 0);
  CHECK(fs::is_symlink(device_link));
  CHECK(isCharacterDevice(device));
}

TEST_CASE("output safety: a symlink planted at a predictable temporary name is not followed", "[cli][output]") {
  const ScratchDir dir("out-planted");
  const std::string victim = dir.write("victim", "precious\n");
  const std::string out = dir / "out.json";
  // The old writer used OUT.tmp.<pid>: plant links for the next process ids.
  long last_pid = 0;
  std::ifstream("/proc/sys/kernel/ns_last_pid") >> last_pid;
  REQUIRE(last_pid > 0);
  for (long pid = last_pid + 1; pid <= last_pid + 400; ++pid)
    fs::create_symlink(victim, out + ".tmp." + std::to_string(pid));
  const CliResult r = runCli({"bounds", network(), "-o", out});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(readFileBytes(victim) == "precious\n");
  CHECK(nlohmann::json::parse(readFileBytes(out), nullptr, false).contains("lines"));
  CHECK(entriesIn(dir) == 402);
}

TEST_CASE("output safety: -o onto a folder, into a missing or read-only folder or past a full disk: exit 2 naming the path",
          "[cli][output]") {
  const ScratchDir dir("out-bad-path");
  fs::permissions(dir.path(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
  SECTION("a folder") {
    const CliResult r = runCli({"bounds", network(), "-o", dir.path().string()});
    CHECK(r.exit_code == 2);
    CHECK(r.err == "cedplan: error: cannot write " + dir.path().string() + ": Is a directory\n");
  }
  SECTION("a missing folder") {
    const std::string out = dir / "missing/out.json";
    const CliResult r = runCli({"design", network(), "-o", out});
    CHECK(r.exit_code == 2);
    CHECK(r.err == "cedplan: error: cannot write " + out + ": No such file or directory\n");
  }
  SECTION("a file where a folder should be") {
    const std::string out = dir.write("plain", "x") + "/out.html";
    const CliResult r = runCli({"run", network(), "--html", out});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("cedplan: error: cannot write " + out + ": Not a directory\n") != std::string::npos);
  }
  SECTION("a read-only folder") {
    const std::string folder = dir / "read-only";
    fs::create_directory(folder);
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    CliChildSetup setup;
    if (::geteuid() == 0) setup.user = 65534;  // root writes anywhere: run as nobody
    const std::string out = folder + "/out.json";
    const CliResult r = runCli({"bounds", network(), "-o", out}, setup);
    CHECK(r.exit_code == 2);
    CHECK(r.err == "cedplan: error: cannot write " + out + ": Permission denied\n");
    CHECK(fs::is_empty(folder));
  }
  SECTION("the disk fills up (a file size limit): the previous file stays, no temporary file is left") {
    const std::string out = dir.write("out.json", "previous\n");
    CliChildSetup setup;
    setup.max_file_size = 256;  // room for the message on stderr (also a file), not for the document
    const CliResult r = runCli({"bounds", network(), "-o", out}, setup);
    CHECK(r.exit_code == 2);
    CHECK(r.err == "cedplan: error: cannot write " + out + ": File too large\n");
    CHECK(readFileBytes(out) == "previous\n");
    CHECK(entriesIn(dir) == 1);
  }
}

TEST_CASE("output safety: an output that is one of the inputs, or both outputs in one file, is refused",
          "[cli][output]") {
  const ScratchDir dir("out-same-file");
  const std::string net = dir.write("net.yaml", readFileBytes(network()));
  SECTION("bounds x.yaml -o x.yaml") {
    const CliResult r = runCli({"bounds", net, "-o", net});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("is the same file as the network file") != std::string::npos);
    CHECK(readFileBytes(net) == readFileBytes(network()));
  }
  SECTION("run -o X --html X") {
    const std::string out = dir / "out";
    const CliResult r = runCli({"run", net, "-o", out, "--html", out});
    CHECK(r.exit_code == 2);
    CHECK(r.err == "cedplan: error: -o " + out + ": is the same file as --html " + out +
                       "; write the output to another file\n");
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("report R -o R, through another spelling of the path") {
    const std::string report = dir.write("r.json", "{}\n");
    const CliResult r = runCli({"report", report, "-o", (dir.path() / "." / "r.json").string()});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("is the same file as the report") != std::string::npos);
    CHECK(readFileBytes(report) == "{}\n");
  }
}

TEST_CASE("output safety: a failed write to standard output exits 2 with the reason", "[cli][output]") {
  CliChildSetup full;
  full.stdout_path = "/dev/full";  // opened as the child's stdout only; every write fails with ENOSPC
  const std::string expected = "cedplan: error: cannot write to standard output: No space left on device\n";
  const ScratchDir dir("out-stdout");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"bounds", network()}, {"validate", network()}, {"design", network()},
        {"generate", "--buses", "4", "-o", dir / "gen"}, {"--help"}, {"bounds", "--help"}}) {
    INFO(args.front() + " " + args.back());
    const CliResult r = runCli(args, full);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(expected) != std::string::npos);
  }
}
