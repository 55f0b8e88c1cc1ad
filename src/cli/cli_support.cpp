#include "cli_support.hpp"

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>

#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/json_report.hpp"

namespace cedplan::cli {

namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) items.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

std::string knownLineIds(const Network& network) {
  std::string ids;
  for (const Line& l : network.lines()) {
    if (ids.size() > 200) return ids + ", ...";
    ids += (ids.empty() ? "" : ", ") + l.id;
  }
  return ids;
}

}  // namespace

KeyLineSet parseKeySet(const Network& network, const std::string& text) {
  KeyLineSet key(network.numLines());
  for (const std::string& id : splitList(text)) {
    const auto line = network.findLine(id);
    if (!line) throw UsageError("--key: no line with id '" + id + "' (lines: " + knownLineIds(network) + ")");
    key.insert(*line);
  }
  return key;
}

void parseBusValues(const Network& network, const std::string& option, const std::string& text,
                    std::vector<double>& values) {
  for (const std::string& item : splitList(text)) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw UsageError(option + ": '" + item + "' is not of the form BUS=VALUE");
    const std::string id = item.substr(0, eq);
    const std::string number = item.substr(eq + 1);
    const auto bus = network.findBus(id);
    if (!bus) throw UsageError(option + ": no bus with id '" + id + "'");
    double value = 0.0;
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (ec != std::errc() || end != number.data() + number.size() || !std::isfinite(value))
      throw UsageError(option + ": '" + number + "' (bus " + id + ") is not a finite number");
    values[bus->value()] = value;
  }
}

std::size_t parseByteSize(const std::string& option, const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  const std::string unit(end, text.data() + text.size());
  int shift = -1;
  if (unit.empty() || unit == "B") shift = 0;
  if (unit == "K" || unit == "KiB") shift = 10;
  if (unit == "M" || unit == "MiB") shift = 20;
  if (unit == "G" || unit == "GiB") shift = 30;
  if (ec != std::errc() || end == text.data() || shift < 0 || value == 0)
    throw UsageError(option + ": '" + text + "' is not a positive size in bytes (e.g. 1048576, 64K, 64MiB, 1G)");
  if (value > (std::numeric_limits<std::uint64_t>::max() >> shift) ||
      (value << shift) > std::numeric_limits<std::size_t>::max())
    throw UsageError(option + ": '" + text + "' is too large");
  return static_cast<std::size_t>(value << shift);
}

void emit(const nlohmann::ordered_json& document, const std::optional<std::string>& output) {
  const std::string text = toJsonText(document);
  if (output) {
    // SIGINT/SIGTERM/SIGHUP/SIGQUIT wait until the temporary file is renamed (or removed on failure):
    // an interrupted command leaves the previous file or the complete new one, never the
    // temporary file. A pending signal is delivered when the mask is restored.
    sigset_t stop_signals;
    sigset_t previous;
    sigemptyset(&stop_signals);
    for (const int number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&stop_signals, number);
    pthread_sigmask(SIG_BLOCK, &stop_signals, &previous);
    try {
      writeFileAtomically(*output, text);
    } catch (...) {
      pthread_sigmask(SIG_SETMASK, &previous, nullptr);
      throw;
    }
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  } else {
    writeStdout(text);
  }
}

namespace {
[[noreturn]] void stdoutFailed(int error) {
  throw UsageError(std::string("cannot write to standard output: ") + std::strerror(error != 0 ? error : EIO));
}
}  // namespace

void writeStdout(const std::string& text) {
  std::cout.flush();  // anything printed through std::cout goes first (it shares stdout's buffer)
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0 ||
      std::ferror(stdout) != 0)
    stdoutFailed(errno);
}

void finishStdout() {
  errno = 0;
  std::cout.flush();
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0 || !std::cout) stdoutFailed(errno);
}

void refuseSameFile(const std::string& output_option, const std::string& output, const std::string& other_option,
                    const std::string& other) {
  namespace fs = std::filesystem;
  std::error_code ec;
  bool same = fs::equivalent(output, other, ec);  // the same file, also through links
  if (ec) {                                       // one of them does not exist (yet)
    const fs::path a = fs::weakly_canonical(output, ec);
    const fs::path b = ec ? fs::path() : fs::weakly_canonical(other, ec);
    same = !ec && a == b;
  }
  if (same)
    throw UsageError(output_option + " " + output + ": is the same file as " + other_option + " " + other +
                     "; write the output to another file");
}

}  // namespace cedplan::cli
