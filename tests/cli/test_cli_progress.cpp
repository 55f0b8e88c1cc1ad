// Progress line and Ctrl-C (issue 6, part 3): the line appears only on a terminal and not with
// --quiet; SIGINT stops run, search and batch with their partial results marked (exit 130).
// A pseudo-terminal (openpty) stands in for the user's terminal: it carries stderr only, stdout
// goes to a file. SIGKILL/SIGTERM atomicity of the outputs is test_cli_reliability.cpp's.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/json_schema.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_files.hpp"

using cedplan::testing::CliResult;
using cedplan::testing::runCli;
using cedplan::testing::schemaViolations;
using cedplan::testing::sourcePath;
using nlohmann::json;

using cedplan::testing::readFileBytes;
using cedplan::testing::scratchPath;

namespace {

const std::string kSixBus = sourcePath("examples/six_bus_radial.yaml");

struct PtyRun {
  int exit_code = -1;
  std::string terminal;  // everything written to stderr (the terminal)
  std::string out;       // stdout
  bool interrupted = false;  // SIGINT was sent
  bool killed = false;       // ended by a signal (not by exit)
};

// Runs cedplan with stderr on a pseudo-terminal, stdout to a file, stdin /dev/null. When
// `interrupt_when` is given, SIGINT is sent once (the first time the terminal text matches it).
// With `twice`, the first SIGINT waits 300 ms after the match and more follow it. With
// `stdout_stalled`, stdout is a pipe that is read only once the process has ended: a write of
// more than the pipe's 64 KiB blocks, like output to a consumer that stopped reading.
PtyRun runOnTerminal(const std::vector<std::string>& args, const std::optional<std::regex>& interrupt_when = {},
                     bool twice = false, bool stdout_stalled = false) {
  int master = -1, slave = -1;
  REQUIRE(::openpty(&master, &slave, nullptr, nullptr, nullptr) == 0);
  char out_name[] = "/tmp/cedplan-progress-out-XXXXXX";
  int out_fd = ::mkstemp(out_name);
  REQUIRE(out_fd >= 0);
  int stalled[2] = {-1, -1};
  if (stdout_stalled) {
    REQUIRE(::pipe(stalled) == 0);
    ::close(out_fd);
    out_fd = stalled[1];
  }
  std::vector<std::string> argv_strings{CEDPLAN_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null_fd = ::open("/dev/null", O_RDONLY);
    ::dup2(null_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(slave, 2);
    ::close(master);
    ::close(slave);
    if (stalled[0] >= 0) ::close(stalled[0]);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(slave);
  ::close(out_fd);
  PtyRun run;
  int status = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  for (;;) {
    pollfd fd{master, POLLIN, 0};
    if (::poll(&fd, 1, 50) > 0) {
      char buffer[4096];
      const ssize_t n = ::read(master, buffer, sizeof buffer);
      if (n > 0) {
        run.terminal.append(buffer, static_cast<std::size_t>(n));
        if (interrupt_when && !run.interrupted && std::regex_search(run.terminal, *interrupt_when)) {
          if (twice) ::usleep(300000);  // well into the next step, past its look at the flag
          ::kill(pid, SIGINT);
          run.interrupted = true;
          // Then SIGINT again every 300 ms until the process ends (a signal sent while one is
          // still pending, before the process was scheduled, would count as one).
          for (int k = 0; twice && !exited && k < 20; ++k) {
            ::usleep(300000);
            if (::waitpid(pid, &status, WNOHANG) == pid) exited = true;
            else ::kill(pid, SIGINT);
          }
        }
        continue;
      }
      if (exited) break;  // EIO: the child's end is closed and everything is read
    } else if (exited) {
      break;
    }
    if (!exited && ::waitpid(pid, &status, WNOHANG) == pid) exited = true;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ::close(master);
      FAIL("cedplan did not finish within 5 minutes");
    }
  }
  ::close(master);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  run.killed = WIFSIGNALED(status);
  if (stdout_stalled) {
    char buffer[65536];
    for (ssize_t n; (n = ::read(stalled[0], buffer, sizeof buffer)) > 0;) run.out.append(buffer, static_cast<std::size_t>(n));
    ::close(stalled[0]);
  } else {
    run.out = readFileBytes(out_name);
  }
  std::remove(out_name);
  return run;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// Network files for a batch: small generated meshes (each designs in milliseconds), listed.
std::string generatedList(const std::string& dir, std::size_t count) {
  std::filesystem::remove_all(dir);
  const CliResult g = runCli({"generate", "--buses", "8", "--extra-lines", "1", "--count", std::to_string(count),
                              "--seed", "5", "-o", dir});
  INFO(g.err);
  REQUIRE(g.exit_code == 0);
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() == count);
  const std::string list = dir + ".list";
  std::ofstream out(list);
  for (const std::string& f : files) out << f << "\n";
  return list;
}

}  // namespace

TEST_CASE("progress: with stderr not a terminal nothing but the summary is written", "[cli][progress]") {
  const std::string report = scratchPath("progress", "quiet-report.json");
  const CliResult plain = runCli({"run", kSixBus, "-o", report});
  REQUIRE(plain.exit_code == 0);
  const CliResult quiet = runCli({"--quiet", "run", kSixBus, "-o", report});
  REQUIRE(quiet.exit_code == 0);
  // The human summary only: it opens with its title, no carriage return, no progress text;
  // and --quiet (which only silences progress) changes nothing when there is none.
  CHECK(plain.err.rfind("cedplan run: ", 0) == 0);
  CHECK(plain.err.find('\r') == std::string::npos);
  CHECK(plain.err.find("ETA") == std::string::npos);
  CHECK(plain.err.find("verify:") == std::string::npos);
  CHECK(plain.err == quiet.err);
  CHECK_THAT(plain.err, Catch::Contains("verified 65 scenarios") && Catch::Contains("  verdict: "));
  // search and batch: stdout/-o is the result; stderr empty (search) or batch's one summary line.
  const CliResult search = runCli({"search", kSixBus});
  REQUIRE(search.exit_code == 0);
  CHECK(search.err.empty());
  const std::string out = scratchPath("progress", "quiet.jsonl");
  std::filesystem::remove(out);
  const CliResult batch = runCli({"batch", kSixBus, "-o", out});
  REQUIRE(batch.exit_code == 0);
  CHECK(lines(batch.err).size() == 1);
  CHECK(batch.err.find('\r') == std::string::npos);
  std::filesystem::remove(out);
  std::filesystem::remove(report);
}

TEST_CASE("progress: on a terminal run draws 'verify: k/n scenarios ... ETA', --quiet silences it", "[cli][progress]") {
  const std::string report = scratchPath("progress", "tty-report.json");
  const PtyRun shown = runOnTerminal({"run", kSixBus, "--samples", "150", "-o", report});
  INFO(shown.terminal);
  REQUIRE(shown.exit_code == 0);
  // 15 scenarios besides the samples (the file's, 10 stress, 4 duty corners; 65 with the default 50 samples: test above).
  CHECK(shown.terminal.find("verify: 0/165 scenarios") != std::string::npos);
  CHECK(std::regex_search(shown.terminal, std::regex(R"(verify: [0-9]+/165 scenarios  [0-9]+% ETA [0-9]+:[0-9]{2})")));
  CHECK(shown.terminal.find("verify: 165/165 scenarios  100%") != std::string::npos);
  // Erased before the summary: carriage return, blanks over the last line, carriage return.
  const std::size_t summary = shown.terminal.find("cedplan run: ");
  REQUIRE(summary != std::string::npos);
  CHECK(shown.terminal.find("verify:", summary) == std::string::npos);
  CHECK(std::regex_search(shown.terminal.substr(0, summary), std::regex("\r {20,}\r$")));

  const PtyRun quiet = runOnTerminal({"run", kSixBus, "--samples", "150", "-o", report, "--quiet"});
  REQUIRE(quiet.exit_code == 0);
  CHECK(quiet.terminal.find("verify:") == std::string::npos);
  CHECK(quiet.terminal.find("ETA") == std::string::npos);
  CHECK(quiet.terminal.rfind("cedplan run: ", 0) == 0);
  std::filesystem::remove(report);
}

TEST_CASE("progress: Ctrl-C during run's verification writes the scenarios so far, interrupted, exit 130", "[cli][progress]") {
  const std::string report = scratchPath("progress", "interrupted-report.json");
  std::filesystem::remove(report);
  // 2000 samples take minutes; interrupt once the line shows a few scenarios verified.
  const PtyRun r = runOnTerminal({"run", kSixBus, "--samples", "2000", "-o", report},
                                 std::regex(R"(verify: [1-9][0-9]*/2015 scenarios)"));
  INFO(r.terminal);
  REQUIRE(r.interrupted);
  CHECK(r.exit_code == 130);
  const json doc = json::parse(readFileBytes(report));  // complete JSON, or this throws
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  CHECK(doc["interrupted"] == true);
  CHECK(doc["verdict"]["status"] == "interrupted");
  CHECK(doc["verdict"]["valid"] == false);
  // 11 file and stress scenarios + 2000 samples planned; fewer verified, each one complete.
  CHECK(doc["verdict"]["scenarios_planned"] == 2015);
  const std::size_t verified = doc["scenarios"].size();
  CHECK(verified >= 1);
  CHECK(verified < 2015);
  CHECK(doc["verdict"]["scenarios"] == verified);
  for (const json& s : doc["scenarios"]) {
    CHECK(s["ced"]["status"] == "ok");
    CHECK(s["droop"].contains("synchronized"));
  }
  CHECK_THAT(doc["verdict"]["reasons"][0].get<std::string>(),
             Catch::Contains("interrupted after " + std::to_string(verified) + " of 2015 scenarios"));
  CHECK_THAT(r.terminal, Catch::Contains("verdict: interrupted"));
  std::filesystem::remove(report);
}

TEST_CASE("progress: Ctrl-C during a search ends it like a time limit, marked interrupted", "[cli][progress]") {
  // A radial network of 20 lines: 2^20 subsets, more than 200000 of them satisficing under the
  // tightened test, so Procedure 5.2's walk takes seconds (measured: over 5 s).
  const std::string dir = scratchPath("progress", "search-net");
  std::filesystem::remove_all(dir);
  REQUIRE(runCli({"generate", "--buses", "21", "--count", "1", "--seed", "1", "-o", dir}).exit_code == 0);
  const std::string net = std::filesystem::directory_iterator(dir)->path().string();
  const PtyRun r = runOnTerminal({"search", net, "--mode", "all", "--force", "--method", "tightened"},
                                 std::regex(R"(search: [0-9]{3,}/1048576 sets tested)"));
  INFO(r.terminal);
  REQUIRE(r.interrupted);
  CHECK(r.exit_code == 130);
  const json doc = json::parse(r.out);
  CHECK(schemaViolations(doc, "search.schema.json").empty());
  CHECK(doc["interrupted"] == true);
  CHECK(doc["complete"] == false);
  CHECK(doc["tested"].get<std::uint64_t>() < 1048576);
  CHECK_THAT(doc["note"].get<std::string>(), Catch::Contains("stopped by an interrupt"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("progress: Ctrl-C during batch keeps whole lines only, exit 130, and a rerun completes it", "[cli][progress]") {
  // Enough networks that the batch is still running at the Ctrl-C; the sanitized build is slower.
  const std::size_t count = CEDPLAN_SANITIZED_BUILD ? 16 : 60;
  const std::string list = generatedList(scratchPath("progress", "batch-nets"), count);
  const std::string out = scratchPath("progress", "interrupted.jsonl"), reference = scratchPath("progress", "reference.jsonl");
  std::filesystem::remove(out);
  std::filesystem::remove(reference);
  // A work budget and no wall clock: batch's default 0.1 s search limit can cut a search on a loaded
  // (or sanitized) build, and the comparison below needs each line to be the same in every run.
  const std::vector<std::string> batch{"batch", "--list", list, "-j", "2", "--search-budget", "1000000", "-o"};
  const auto with = [&](const std::string& output) {
    std::vector<std::string> args = batch;
    args.push_back(output);
    return args;
  };
  const PtyRun r = runOnTerminal(with(out),
                                 std::regex(R"(batch: [1-9][0-9]*/)" + std::to_string(count) + " files"));
  INFO(r.terminal);
  REQUIRE(r.interrupted);
  CHECK(r.exit_code == 130);
  CHECK_THAT(r.terminal, Catch::Contains("interrupted") && Catch::Contains("run the same command again"));
  const std::string partial = readFileBytes(out);
  REQUIRE(!partial.empty());
  CHECK(partial.back() == '\n');  // no partial line
  const std::vector<std::string> rows = lines(partial);  // the header line, then a row per network
  REQUIRE(!rows.empty());
  CHECK(json::parse(rows[0]).contains("cedplan_batch"));
  CHECK(rows.size() < 1 + count);
  for (std::size_t i = 1; i < rows.size(); ++i) CHECK(json::parse(rows[i]).contains("status"));

  const CliResult resumed = runCli(with(out));
  REQUIRE(resumed.exit_code == 0);
  CHECK_THAT(resumed.err, Catch::Contains(std::to_string(rows.size() - 1) + " already in"));
  const CliResult whole = runCli(with(reference));
  REQUIRE(whole.exit_code == 0);
  CHECK(lines(readFileBytes(out)).size() == 1 + count);
  CHECK(readFileBytes(out) == readFileBytes(reference));  // the same lines, in input order, as one uninterrupted run
  std::filesystem::remove(out);
  std::filesystem::remove(reference);
}

TEST_CASE("progress: a second Ctrl-C kills at once while the first one's partial report is stuck in a write",
          "[cli][progress]") {
  // Every stage now stops within one step of the first Ctrl-C, so the wait it may leave is the
  // write of the partial report: to a stdout nobody reads (a 300-bus report is far more than a
  // pipe's 64 KiB) it blocks, and only the second Ctrl-C, the default action again, ends it.
  const std::string dir = scratchPath("progress", "killed-net");
  std::filesystem::remove_all(dir);
  const CliResult g = runCli({"generate", "--buses", "300", "--seed", "3", "-o", dir});
  REQUIRE(g.exit_code == 0);
  const std::string net = dir + "/generated-3.yaml";
  const PtyRun r = runOnTerminal({"run", net, "--samples", "0", "--search-budget", "2000"},
                                 std::regex(R"(verify: [1-9][0-9]*/[0-9]+ scenarios)"), /*twice=*/true,
                                 /*stdout_stalled=*/true);
  INFO(r.terminal);
  REQUIRE(r.interrupted);
  CHECK(r.killed);
  CHECK(r.exit_code == 128 + SIGINT);
  // On the plain build the kill comes while the write blocks (the pipe is full: out holds 64 KiB);
  // on a slower (sanitizer) build it may come during the step the first Ctrl-C was waiting for.
  std::filesystem::remove_all(dir);
}

TEST_CASE("progress: run --time-limit bounds the whole run, which ends stopped by the time limit (exit 1)",
          "[cli][progress][time-limit]") {
  const std::string report = scratchPath("progress", "time-limited-report.json");
  std::filesystem::remove(report);
  // 20000 samples take about 15 s on two cores (2000 took 1.6 s on 2026-12-22); a limit of 2 s
  // ends the run during the verification.
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = runCli({"run", kSixBus, "--samples", "20000", "--time-limit", "2", "-o", report});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(seconds < 60.0);  // not the minutes of the whole verification (a loose bound: CI machines vary)
  const json doc = json::parse(readFileBytes(report));
  CHECK(schemaViolations(doc, "run.schema.json").empty());
  CHECK(doc["interrupted"] == true);
  CHECK(doc["stopped_by"] == "time_limit");
  CHECK(doc["verdict"]["status"] == "interrupted");
  CHECK(doc["verdict"]["valid"] == false);
  // 1 from the file + 20000 samples, with up to 10 stress points and 4 duty corners: fewer of those
  // when the limit ran out during the design's comparison of alternatives or the stress LPs.
  const std::size_t planned = doc["verdict"]["scenarios_planned"].get<std::size_t>();
  CHECK(planned >= 20001);
  CHECK(planned <= 20015);
  CHECK(doc["verdict"]["scenarios"].get<std::size_t>() < planned);
  for (const json& s : doc["scenarios"]) CHECK(s["ced"]["status"] == "ok");  // a cut-short run is never kept
  CHECK_THAT(doc["verdict"]["reasons"][0].get<std::string>(), Catch::Contains("stopped by the time limit after"));
  CHECK_THAT(r.err, Catch::Contains("verdict: interrupted"));
  std::filesystem::remove(report);
}
