// `cedplan batch`: design many networks, one JSON line each, resumable and shardable.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "cedplan/analysis/design.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/json_report.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "progress_line.hpp"

namespace cedplan::cli {

namespace {

using json = nlohmann::ordered_json;

// Work budget of each network's key line search (--search-budget; tests + branch-and-bound
// nodes) when neither it nor --time-limit is given: what a stopped search of a generated 30-bus
// network (3 chords) did in the former 0.1 s default (4000-9000 on the loaded 2-core dev machine,
// median 8800), and the same lines on any machine (docs/batch.md).
constexpr std::uint64_t kBatchSearchBudget = 10000;

std::vector<std::string> inputsOf(const BatchCommandOptions& options) {
  std::vector<std::string> inputs = options.files;
  if (options.list) {
    std::ifstream in(*options.list);
    if (!in) throw UsageError("--list: cannot read " + *options.list);
    for (std::string line; std::getline(in, line);) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
      if (!line.empty() && line[0] != '#') inputs.push_back(line);
    }
  }
  if (inputs.empty()) throw UsageError("batch: no network files given (FILES... or --list FILE)");
  return inputs;
}

// "i/n" -> keep inputs whose 0-based position p has p % n == i - 1.
std::vector<std::string> shardOf(const std::vector<std::string>& inputs, const std::optional<std::string>& shard) {
  if (!shard) return inputs;
  std::size_t i = 0, n = 0;
  char slash = 0;
  std::istringstream in(*shard);
  if (!(in >> i >> slash >> n) || slash != '/' || n == 0 || i == 0 || i > n || !in.eof())
    throw UsageError("--shard: '" + *shard + "' is not of the form i/n with 1 <= i <= n");
  std::vector<std::string> out;
  for (std::size_t p = 0; p < inputs.size(); ++p)
    if (p % n == i - 1) out.push_back(inputs[p]);
  return out;
}

// Files already in OUT (complete lines only). A partial last line, left by a killed run, is cut
// off so that appending continues on a line boundary.
std::set<std::string> finishedFiles(const std::string& output) {
  std::set<std::string> done;
  std::ifstream in(output, std::ios::binary);
  if (!in) return done;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::size_t end = text.rfind('\n');
  const std::size_t keep = end == std::string::npos ? 0 : end + 1;
  if (keep != text.size() && ::truncate(output.c_str(), static_cast<off_t>(keep)) != 0)
    throw UsageError("cannot repair the partial last line of " + output);
  std::istringstream lines(text.substr(0, keep));
  for (std::string line; std::getline(lines, line);) {
    const json row = json::parse(line, nullptr, false);
    if (row.is_object() && row.contains("file") && row["file"].is_string()) done.insert(row["file"].get<std::string>());
  }
  return done;
}

// One network: never throws; the line says what happened.
std::string designLine(const std::string& path, const DesignCommandOptions& command) {
  json row;
  row["file"] = path;
  try {
    const Network network = loadNetwork(path, command.common.limits);
    const DesignOptions options = designOptions(network, command);
    const Design design = designConfiguration(network, options);
    row["status"] = design.valid ? "ok" : "no_valid_configuration";
    row["exit_code"] = design.valid ? kDone : kNoValidConfiguration;
    row["result"] = designReport(network, options, design);
  } catch (const InputError& e) {
    row["status"] = "invalid_input";
    row["exit_code"] = kBadInput;
    json errors = json::array();
    for (const Diagnostic& d : e.diagnostics()) errors.push_back(d.format());
    row["errors"] = std::move(errors);
  } catch (const UsageError& e) {
    row["status"] = "invalid_input";
    row["exit_code"] = kBadInput;
    row["errors"] = json::array({e.what()});
  } catch (const std::exception& e) {
    row["status"] = "internal_error";
    row["exit_code"] = kInternalError;
    row["errors"] = json::array({e.what()});
  }
  return row.dump() + "\n";
}

// Appends whole lines with one write each, so a kill can cut at most the line being written.
class LineAppender {
 public:
  explicit LineAppender(const std::string& path) : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644)) {
    if (fd_ < 0) throw UsageError("-o: cannot open " + path + " for appending");
  }
  ~LineAppender() { ::close(fd_); }
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  void append(const std::string& line) {
    std::size_t written = 0;
    while (written < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
      if (n <= 0) throw std::runtime_error("write to the batch output failed");
      written += static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_;
};

}  // namespace

int runBatch(const BatchCommandOptions& options_in) {
  BatchCommandOptions options = options_in;
  // A sweep cannot afford the interactive 50 s search per network; a work budget (not a wall
  // clock) keeps its output the same on a busy or a faster machine.
  if (!options.design.time_limit && !options.design.search_budget) options.design.search_budget = kBatchSearchBudget;
  if (options.jobs == 0) throw UsageError("-j: must be at least 1");
  const std::vector<std::string> all = shardOf(inputsOf(options), options.shard);
  const std::set<std::string> done = finishedFiles(options.output);
  std::vector<std::string> todo;
  for (const std::string& f : all)
    if (done.count(f) == 0) todo.push_back(f);
  LineAppender out(options.output);

  // Workers design networks in any order; lines are written in input order. On an interrupt no
  // further network is started, the ones started are finished and written, and the batch stops
  // on a line boundary (a rerun continues with the rest).
  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(options.quiet));
  std::vector<std::optional<std::string>> lines(todo.size());
  std::size_t started = 0;  // under `mutex`: networks handed to a worker, todo[0, started)
  bool closed = false;      // under `mutex`: start no more (interrupted)
  std::mutex mutex;
  std::condition_variable ready;
  const auto work = [&] {
    for (;;) {
      std::size_t i = 0;
      {
        const std::lock_guard lock(mutex);
        if (closed || started == todo.size() || progress.stopRequested()) return;
        i = started++;
      }
      std::string line = designLine(todo[i], options.design);
      {
        const std::lock_guard lock(mutex);
        lines[i] = std::move(line);
      }
      ready.notify_one();
    }
  };
  std::vector<std::jthread> workers;
  const unsigned threads = std::min<unsigned>(options.jobs, static_cast<unsigned>(std::max<std::size_t>(todo.size(), 1)));
  for (unsigned t = 0; t < threads; ++t) workers.emplace_back(work);
  std::size_t failed = 0;
  std::size_t written = 0;
  progress.advance(ProgressStage::Batch, 0, todo.size());
  while (written < todo.size()) {
    std::unique_lock lock(mutex);
    // A signal handler cannot notify a condition variable: look at the interrupt flag a few
    // times a second while waiting.
    while (!lines[written] && !(closed && written >= started)) {
      if (progress.stopRequested()) closed = true;
      ready.wait_for(lock, std::chrono::milliseconds(100));
    }
    if (!lines[written]) break;  // interrupted, and every started network is written
    const std::string line = std::move(*lines[written]);
    lines[written].reset();
    lock.unlock();
    out.append(line);
    if (line.find("\"status\":\"ok\"") == std::string::npos) ++failed;
    ++written;
    progress.advance(ProgressStage::Batch, written, todo.size());
  }
  progress.finish();
  if (written < todo.size()) {
    std::cerr << "cedplan batch: interrupted: " << written << " of " << todo.size() << " designed and written to "
              << options.output << " (" << failed << " without a valid configuration or with errors); "
              << "run the same command again to continue\n";
    return interruptExitCode();
  }
  std::cerr << "cedplan batch: " << todo.size() << " designed (" << failed << " without a valid configuration or with errors), "
            << all.size() - todo.size() << " already in " << options.output << "\n";
  return kDone;
}

}  // namespace cedplan::cli
