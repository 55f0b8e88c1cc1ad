// Output reliability (issue 5, item 5): byte-identical JSON for the same input and options,
// numbers that round-trip, batch output that survives SIGKILL, and `-o FILE` that is either
// the previous file or a complete new one after SIGTERM / SIGINT. Processes are started with
// fork/exec and waited for with a deadline, so no test here can hang.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <bit>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/analysis/flow_bounds.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/json_report.hpp"
#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::readFileBytes;
using cedplan::testing::ScratchDir;
using cedplan::testing::writeFileBytes;

namespace {

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::sourcePath;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A cedplan process started in the background; killed (SIGKILL) if still running at destruction.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args, const std::string& log) {
    std::vector<std::string> strings{CEDPLAN_BINARY};
    strings.insert(strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : strings) argv.push_back(s.data());
    argv.push_back(nullptr);
    // The constructor returns once the child runs cedplan: until exec it is a copy of this test
    // process, whose signal handlers (Catch2's) must not receive the test's signals. A
    // close-on-exec pipe reports the exec.
    int exec_pipe[2];
    REQUIRE(::pipe2(exec_pipe, O_CLOEXEC) == 0);
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      ::close(exec_pipe[0]);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      const int null_fd = ::open("/dev/null", O_RDWR);
      const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(null_fd, 0);
      ::dup2(null_fd, 1);
      ::dup2(log_fd, 2);
      ::execv(argv[0], argv.data());
      const char failed = 1;
      (void)!::write(exec_pipe[1], &failed, 1);
      ::_exit(127);
    }
    ::close(exec_pipe[1]);
    char failed = 0;
    ssize_t n = 0;
    while ((n = ::read(exec_pipe[0], &failed, 1)) < 0 && errno == EINTR) {
    }
    ::close(exec_pipe[0]);
    REQUIRE(n == 0);  // EOF: the exec succeeded
  }
  ~Child() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  [[nodiscard]] bool running() {
    if (finished_) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      finished_ = true;
      status_ = status;
    }
    return !finished_;
  }
  void signal(int number) const { REQUIRE(::kill(pid_, number) == 0); }

  // Waits at most `limit`; the test fails (and the child is killed) past it.
  int wait(std::chrono::seconds limit) {
    const auto deadline = Clock::now() + limit;
    while (running()) {
      if (Clock::now() > deadline) {
        FAIL("cedplan did not finish within " << limit.count() << " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return status_;
  }

 private:
  pid_t pid_ = -1;
  bool finished_ = false;
  int status_ = 0;
};

std::uint64_t bitsOf(double value) { return std::bit_cast<std::uint64_t>(value); }

// A JSON number, or the SPEC §11 strings "inf" / "-inf", as the double it stands for.
double numberOf(const json& value) {
  if (value.is_string()) {
    if (value == "inf") return std::numeric_limits<double>::infinity();
    if (value == "-inf") return -std::numeric_limits<double>::infinity();
    FAIL("not a number: " << value.dump());
  }
  REQUIRE(value.is_number());
  return value.get<double>();
}

// Generated networks (10 buses, one chord; some designable, some not) and a list of them, in a
// fixed order. The batches are given a work budget (--search-budget) and no wall-clock limit, so
// the output cannot depend on the machine's speed (a sanitized CI build once cut a design).
std::string generatedList(const ScratchDir& dir, std::size_t count = 40) {
  const CliResult generated = runCli({"generate", "--buses", "10", "--extra-lines", "1", "--count",
                                      std::to_string(count), "--seed", "20", "-o", dir / "nets"});
  INFO(generated.err);
  REQUIRE(generated.exit_code == 0);
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "nets")) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() == count);
  std::string list;
  for (const std::string& f : files) list += f + "\n";
  writeFileBytes(dir / "list.txt", list);
  return dir / "list.txt";
}

}  // namespace

TEST_CASE("reliability: the same input and options give byte-identical JSON", "[cli][reliability]") {
  const std::string radial = sourcePath("examples/six_bus_radial.yaml");
  const std::string grid = sourcePath("examples/grid_tied3.yaml");
  const std::vector<std::vector<std::string>> commands{
      {"bounds", radial, "--key", "3-4"},
      {"bounds", radial, "--method", "lp"},
      {"search", radial},
      {"search", radial, "--mode", "minimal", "--method", "lp", "--threads", "2"},
      {"design", radial},
      {"design", grid, "--placement", "symmetric"},
      {"run", grid, "--samples", "4", "--seed", "7", "--no-stress"},
  };
  for (const auto& command : commands) {
    std::string name;
    for (const std::string& a : command) name += a.substr(a.rfind('/') + 1) + " ";
    DYNAMIC_SECTION(name) {
      const CliResult first = runCli(command);
      const CliResult second = runCli(command);
      INFO(first.err);
      CHECK((first.exit_code == 0 || first.exit_code == 1));
      CHECK(first.exit_code == second.exit_code);
      CHECK(first.out.size() > 100);
      CHECK(first.out == second.out);
      CHECK(json::parse(first.out).is_object());
    }
  }
  SECTION("run -o: two files with equal bytes; another seed gives other samples") {
    const ScratchDir dir{"reliability"};
    const std::vector<std::string> base{"run", grid, "--samples", "4", "--no-stress", "-o"};
    auto with = [&](const std::string& out, const std::string& seed) {
      std::vector<std::string> args = base;
      args.insert(args.end(), {out, "--seed", seed});
      return runCli(args);
    };
    REQUIRE(with(dir / "a.json", "7").exit_code == 0);
    REQUIRE(with(dir / "b.json", "7").exit_code == 0);
    REQUIRE(with(dir / "c.json", "8").exit_code == 0);
    CHECK(readFileBytes(dir / "a.json") == readFileBytes(dir / "b.json"));
    CHECK(readFileBytes(dir / "a.json") != readFileBytes(dir / "c.json"));  // the seed is used
  }
}

TEST_CASE("reliability: batch -j1 and -j2 write the same file", "[cli][reliability]") {
  const ScratchDir dir{"reliability"};
  const std::string list = generatedList(dir, 12);
  const CliResult one = runCli({"batch", "--list", list, "-j", "1", "--search-budget", "1000000", "-o", dir / "one.jsonl"});
  const CliResult two = runCli({"batch", "--list", list, "-j", "2", "--search-budget", "1000000", "-o", dir / "two.jsonl"});
  INFO(one.err << two.err);
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  const std::string text = readFileBytes(dir / "one.jsonl");
  CHECK(splitLines(text).size() == 1 + 12);  // the header line and a row per input
  CHECK(text == readFileBytes(dir / "two.jsonl"));
}

TEST_CASE("reliability: JSON numbers round-trip to the library's doubles bit for bit", "[cli][reliability]") {
  SECTION("the writer itself") {
    const std::vector<double> values{0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 5e-324, 1.7976931348623157e308,
                                     -0.0, 123456789.123456789, std::nextafter(1.0, 2.0), 19.0 / 3.5 * 1.1};
    nlohmann::ordered_json doc = nlohmann::ordered_json::array();
    for (const double v : values) doc.push_back(v);
    const json back = json::parse(cedplan::toJsonText(doc));
    REQUIRE(back.size() == values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      INFO(values[i] << " written as " << back[i].dump());
      CHECK(bitsOf(back[i].get<double>()) == bitsOf(values[i]));
    }
  }
  SECTION("bounds --method lp vs boundLineFlows") {
    const std::string path = sourcePath("examples/six_bus_radial.yaml");
    const cedplan::Network network = cedplan::loadNetwork(path);
    const cedplan::KeyLineSet key(network.numLines());
    const cedplan::FlowBounds bounds =
        cedplan::boundLineFlows(network, key, cedplan::BoundOptions{cedplan::BoundMethod::Lp, true});
    const CliResult cli = runCli({"bounds", path, "--method", "lp"});
    REQUIRE(cli.exit_code == 0);
    const json doc = json::parse(cli.out);
    REQUIRE(doc["lines"].size() == network.numLines());
    for (std::size_t l = 0; l < network.numLines(); ++l) {
      CHECK(bitsOf(numberOf(doc["lines"][l]["ub"])) == bitsOf(bounds.lines[l].ub));
      CHECK(bitsOf(numberOf(doc["lines"][l]["lb"])) == bitsOf(bounds.lines[l].lb));
    }
  }
  SECTION("design vs designByWorstCase: tau, gamma_max, epsilon") {
    const std::string path = sourcePath("examples/grid_tied3.yaml");
    const cedplan::Network network = cedplan::loadNetwork(path);
    const cedplan::Design design = cedplan::designByWorstCase(network, cedplan::DesignOptions{}).design;
    REQUIRE(design.valid);
    const CliResult cli = runCli({"design", path});
    REQUIRE(cli.exit_code == 0);
    const json doc = json::parse(cli.out);
    REQUIRE(doc["ced"].size() == design.ced.size());
    REQUIRE_FALSE(design.ced.empty());
    for (std::size_t i = 0; i < design.ced.size(); ++i) {
      const json& ced = doc["ced"][i];
      CHECK(bitsOf(numberOf(ced["tau_max"])) == bitsOf(design.ced[i].tension.tau_max));
      CHECK(bitsOf(numberOf(ced["tau_min"])) == bitsOf(design.ced[i].tension.tau_min));
      CHECK(bitsOf(numberOf(ced["gamma_max_required"])) == bitsOf(design.ced[i].gamma_max_required));
      CHECK(bitsOf(numberOf(ced["gamma_max"])) == bitsOf(design.ced[i].gamma_max));
      CHECK(bitsOf(numberOf(ced["epsilon"])) == bitsOf(design.ced[i].epsilon));
    }
  }
}

TEST_CASE("reliability: batch killed with SIGKILL mid-run resumes to the uninterrupted output",
          "[cli][reliability][kill]") {
  const ScratchDir dir{"reliability"};
  const std::string list = generatedList(dir);
  const std::vector<std::string> inputs = splitLines(readFileBytes(list));
  const CliResult reference = runCli({"batch", "--list", list, "-j", "1", "--search-budget", "1000000", "-o", dir / "reference.jsonl"});
  INFO(reference.err);
  REQUIRE(reference.exit_code == 0);
  const std::string expected = readFileBytes(dir / "reference.jsonl");
  REQUIRE(splitLines(expected).size() == 1 + inputs.size());  // the header line, one row per input

  const std::string out = dir / "out.jsonl";
  const std::vector<std::string> command{"batch", "--list", list, "-j", "2", "--search-budget", "1000000", "-o", out};
  std::size_t lines_at_kill = 0;
  {
    Child batch(command, dir / "first.log");
    // Poll until some (not all) lines are out, then kill without warning.
    const auto deadline = Clock::now() + std::chrono::seconds(120);
    while (batch.running() && Clock::now() < deadline) {
      const std::string text = readFileBytes(out);
      lines_at_kill = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
      if (lines_at_kill >= 4) break;  // the header and 3 rows
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    REQUIRE(batch.running());  // else the batch finished before the kill: make the inputs slower
    batch.signal(SIGKILL);
    CHECK(WIFSIGNALED(batch.wait(std::chrono::seconds(10))));
  }
  const std::string killed = readFileBytes(out);
  lines_at_kill = static_cast<std::size_t>(std::count(killed.begin(), killed.end(), '\n'));
  INFO("lines when killed: " << lines_at_kill << ", partial tail: " << (killed.empty() || killed.back() != '\n'));
  REQUIRE(lines_at_kill >= 4);
  REQUIRE(lines_at_kill < 1 + inputs.size());
  // What was written before the kill is a prefix of the reference (whole lines, in order).
  CHECK(expected.compare(0, killed.rfind('\n') + 1, killed, 0, killed.rfind('\n') + 1) == 0);

  Child resumed(command, dir / "second.log");
  REQUIRE(WEXITSTATUS(resumed.wait(std::chrono::seconds(300))) == 0);
  INFO(readFileBytes(dir / "second.log"));
  CHECK(readFileBytes(dir / "second.log").find(std::to_string(lines_at_kill - 1) + " already in " + out) != std::string::npos);

  const std::string text = readFileBytes(out);
  const std::vector<std::string> lines = splitLines(text);
  REQUIRE(lines.size() == 1 + inputs.size());
  CHECK(json::parse(lines[0])["cedplan_batch"] == 1);
  std::set<std::string> seen;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const json row = json::parse(lines[i], nullptr, false);
    REQUIRE_FALSE(row.is_discarded());
    REQUIRE(row.is_object());
    CHECK(row["file"] == inputs[i - 1]);  // input order
    CHECK(seen.insert(row["file"].get<std::string>()).second);  // exactly once
  }
  CHECK(text.back() == '\n');
  CHECK(text == expected);  // the design output is deterministic: byte-identical
}

TEST_CASE("reliability: SIGTERM or SIGINT during run -o leaves the previous file or a complete report",
          "[cli][reliability][kill]") {
  const std::string network = sourcePath("examples/six_bus_radial.yaml");
  const std::string previous = "{\"previous\": true}\n";
  for (const int number : {SIGTERM, SIGINT}) {
    for (const int delay_ms : {0, 20, 150, 400, 1000, 2500}) {
      DYNAMIC_SECTION((number == SIGTERM ? "SIGTERM" : "SIGINT") << " after " << delay_ms << " ms") {
        const ScratchDir dir{"reliability"};
        const ScratchDir logs{"reliability"};
        const std::string report = dir / "report.json";
        writeFileBytes(report, previous);
        Child run({"run", network, "--samples", "20", "--seed", "3", "-o", report}, logs / "run.log");
        std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
        const bool signalled = run.running();
        if (signalled) run.signal(number);
        const int status = run.wait(std::chrono::seconds(300));
        INFO("status " << status << ", stderr: " << readFileBytes(logs / "run.log"));

        // Nothing but report.json in its folder: no temporary file left behind.
        std::vector<std::string> names;
        for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
          names.push_back(entry.path().filename().string());
        CHECK(names == std::vector<std::string>{"report.json"});

        const std::string text = readFileBytes(report);
        if (text == previous) {
          CHECK(signalled);  // a run that was left alone must have written its report
        } else {
          const json doc = json::parse(text, nullptr, false);
          REQUIRE_FALSE(doc.is_discarded());  // never a truncated file
          REQUIRE(doc.is_object());
          CHECK(doc["command"] == "run");
          CHECK(text.back() == '\n');
          // Complete, or stopped cleanly on the signal and marked so (docs/progress.md).
          const bool interrupted = doc.contains("interrupted") && doc["interrupted"] == true;
          CHECK((interrupted || doc.contains("verdict")));
          if (interrupted) CHECK(signalled);
        }
      }
    }
  }
}
