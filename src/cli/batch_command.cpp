// `cedplan batch`: design many networks, one JSON line each, resumable and shardable.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/rated_design.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/model/enum_names.hpp"
#include "cedplan/model/worker_pool.hpp"
#include "batch_file.hpp"
#include "cedplan/simulation/key_line_witness.hpp"
#include "cedplan/report/json_report.hpp"
#include "cli_support.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "option_binding.hpp"
#include "progress_line.hpp"

namespace cedplan::cli {

namespace {

using json = nlohmann::ordered_json;

std::vector<std::string> inputsOf(const BatchCommand& options) {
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

struct BatchRow {
  BatchStatus status = BatchStatus::InternalError;
  std::string line;  // the JSON line written for it
};

int exitCodeOf(BatchStatus status) {
  switch (status) {
    case BatchStatus::Ok:
    case BatchStatus::NeedsLargerCedRating: return kDone;  // as run: the rating to give is stated
    case BatchStatus::DroopOutOfRange:
    case BatchStatus::NoValidConfiguration: return kNoValidConfiguration;
    case BatchStatus::InvalidInput: return kBadInput;
    case BatchStatus::InternalError: break;
  }
  return kInternalError;
}

// One network: never throws; the row says what happened.
BatchRow designRow(const std::string& path, const GlobalOptions& global, const DesignOptions& design_options) {
  json row;
  row["file"] = path;
  row["input_hash"] = fileContentHash(path, global.limits);
  BatchStatus status = BatchStatus::InternalError;
  json result;
  json errors = json::array();
  std::vector<Diagnostic> warnings;
  try {
    const Network network = loadInputNetwork(global, path, warnings);
    DesignOptions options = checkedDesignOptions(network, design_options, std::nullopt);
    static_cast<void>(forceWitnessedLines(network, options.search));  // lp-method.md §6
    const RatedDesign rated = designByWorstCase(network, options);
    status = !rated.design.valid                                         ? BatchStatus::NoValidConfiguration
             : rated.rating.status == RatingStatus::WithinRating          ? BatchStatus::Ok
             : rated.rating.status == RatingStatus::NeedsLargerCedRating  ? BatchStatus::NeedsLargerCedRating
             : rated.rating.status == RatingStatus::DroopOutOfRange       ? BatchStatus::DroopOutOfRange
                                                                          : BatchStatus::NoValidConfiguration;
    result = ratedDesignReport(network, options, rated, RemedySearch{});
    row["rating_excess"] = jsonNumber(rated.rating.rating_excess, "rating_excess");
  } catch (const InputError& e) {
    status = BatchStatus::InvalidInput;
    for (const Diagnostic& d : e.diagnostics()) errors.push_back(d.format());
  } catch (const UsageError& e) {
    status = BatchStatus::InvalidInput;
    errors.push_back(e.what());
  } catch (const std::exception& e) {
    status = BatchStatus::InternalError;
    errors.push_back(e.what());
  }
  row["status"] = toString(status);
  row["exit_code"] = exitCodeOf(status);
  if (!warnings.empty()) {
    json texts = json::array();
    for (const Diagnostic& d : warnings) texts.push_back(d.format());
    row["warnings"] = std::move(texts);
  }
  if (result.is_null()) {
    row["errors"] = std::move(errors);
  } else {
    row["result"] = std::move(result);
  }
  return {status, row.dump() + "\n"};
}

// Appends whole lines with one write each, so a kill can cut at most the line being written.
class LineAppender {
 public:
  explicit LineAppender(const std::string& path)
      : path_(path), fd_(::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC)) {
    if (fd_ < 0) throw OutputFileError("cannot append to " + path + ": " + std::strerror(errno));
  }
  ~LineAppender() { ::close(fd_); }
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  void append(const std::string& line) {
    std::size_t written = 0;
    while (written < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw OutputFileError("cannot write " + path_ + ": " + std::strerror(n < 0 ? errno : EIO));
      written += static_cast<std::size_t>(n);
    }
  }

 private:
  std::string path_;
  int fd_;
};

// The rows of OUT that stay: those of inputs not in this run, and those whose input is unchanged
// (the same content hash). The files of the rows that stay are done.
struct Resume {
  std::vector<std::string> kept_rows;
  std::set<std::string> done;
  std::size_t stale = 0;  // rows dropped because their input changed
};

Resume resumeFrom(const BatchOutputFile& existing, const std::vector<std::string>& inputs, const InputLimits& limits) {
  const std::set<std::string> wanted(inputs.begin(), inputs.end());
  Resume resume;
  for (const std::string& line : existing.rows) {
    const json row = json::parse(line, nullptr, false);
    const bool has_file = row.is_object() && row.contains("file") && row["file"].is_string();
    if (!has_file || wanted.count(row["file"].get<std::string>()) == 0) {
      resume.kept_rows.push_back(line);
      continue;
    }
    const std::string file = row["file"].get<std::string>();
    const bool unchanged = row.contains("input_hash") && row["input_hash"] == fileContentHash(file, limits);
    if (unchanged && resume.done.insert(file).second) {
      resume.kept_rows.push_back(line);
    } else {
      ++resume.stale;
    }
  }
  return resume;
}

// Prepares OUT for appending: a new file gets its header; an existing one is checked against the
// header of this run and rewritten (atomically) without a partial last line or stale rows.
// Returns the input files already done.
std::set<std::string> prepareOutput(const BatchCommand& options, const std::string& header_line,
                                    const std::vector<std::string>& inputs, const InputLimits& limits) {
  const BatchOutputFile existing = readBatchOutput(options.output);
  if (!existing.exists) {
    writeFileAtomically(options.output, header_line);
    return {};
  }
  const json header = json::parse(header_line);
  if (existing.header["options_digest"] != header["options_digest"] && !options.force_resume)
    throw UsageError("-o " + options.output + ": was written with other design options or input limits (" +
                     existing.header["options"].dump() + ", now " + header["options"].dump() +
                     "); rerun with its options, write to a new file, or give --force-resume to keep its rows "
                     "and design the rest with the options given now");
  const Resume resume = resumeFrom(existing, inputs, limits);
  if (existing.partial_last_line || resume.stale > 0) {
    std::string text = existing.header_line;
    for (const std::string& row : resume.kept_rows) text += row;
    writeFileAtomically(options.output, text);
  }
  if (resume.stale > 0)
    std::cerr << "cedplan batch: " << resume.stale << " row(s) of " << options.output
              << " were for inputs changed since: designed again\n";
  return resume.done;
}

}  // namespace

int runBatch(const GlobalOptions& global, const BatchCommand& options) {
  if (options.jobs == 0) throw UsageError("-j: must be at least 1");
  throwOnProblems(optionProblems(options.design));
  if (options.list) refuseSameFile("-o", options.output, "--list", *options.list);
  const std::vector<std::string> all = shardOf(inputsOf(options), options.shard);
  for (const std::string& input : all) refuseSameFile("-o", options.output, "the input", input);
  // Started before OUT is touched: a system that cannot start -j threads changes nothing.
  WorkerPool pool(std::min<std::size_t>(options.jobs, std::max<std::size_t>(all.size(), 1)));
  // The workers already fill the cores: each network's design then runs on its worker's thread
  // alone (no search pool, kvl's two blocks one after the other; results do not depend on it).
  DesignOptions design = options.design;
  if (pool.size() > 1) {
    design.search.threads = 1;
    design.search.bounds.threads = 1;
  }
  const std::set<std::string> done =
      prepareOutput(options, batchHeaderLine(options.design, global.limits, global.allow_outside_range), all,
                    global.limits);
  std::vector<std::string> todo;
  for (const std::string& f : all)
    if (done.count(f) == 0) todo.push_back(f);
  LineAppender out(options.output);

  // The workers of the pool design networks in any order; rows are written in input order, by
  // whichever worker completes the next one. On an interrupt no further network is started, the
  // ones started are finished, and the output ends on a line boundary after the last row of the
  // unbroken prefix (a rerun continues with the rest).
  const InterruptScope interrupts;
  ProgressLine progress(progressWanted(global.quiet));
  std::vector<std::optional<BatchRow>> rows(todo.size());
  std::vector<char> skipped(todo.size(), 0);
  std::mutex mutex;        // guards rows, written, failed
  std::size_t written = 0;  // rows [0, written) are in the output
  std::size_t failed = 0;
  progress.advance(ProgressStage::Batch, 0, todo.size());
  pool.run(todo.size(), [&](std::size_t i, std::size_t) {
    if (progress.stopRequested()) {
      skipped[i] = 1;
      return;
    }
    BatchRow row = designRow(todo[i], global, design);
    const std::lock_guard lock(mutex);
    rows[i] = std::move(row);
    while (written < rows.size() && rows[written]) {
      out.append(rows[written]->line);
      if (rows[written]->status != BatchStatus::Ok) ++failed;
      rows[written].reset();
      ++written;
      progress.advance(ProgressStage::Batch, written, todo.size());
    }
  });
  progress.finish();
  if (written < todo.size()) {
    std::cerr << "cedplan batch: interrupted: " << written << " of " << todo.size() << " designed and written to "
              << options.output << " (" << failed << " not ok: without a valid configuration, outside a rating, or with errors); "
              << "run the same command again to continue\n";
    return interruptExitCode();
  }
  std::cerr << "cedplan batch: " << todo.size() << " designed (" << failed << " not ok: without a valid configuration, outside a rating, or with errors), "
            << all.size() - todo.size() << " already in " << options.output << "\n";
  return kDone;
}

}  // namespace cedplan::cli
