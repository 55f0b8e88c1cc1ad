#include "support/fuzz_entry_points.hpp"

#include <string>
#include <variant>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/io/importers.hpp"
#include "cedplan/io/network_loader.hpp"
#include "cedplan/report/json_report.hpp"
#include "cedplan/report/outcome_text.hpp"

namespace cedplan::fuzzing {

namespace {

const std::string kYamlName = "fuzz.yaml";
const std::string kMatpowerName = "fuzz.m";

// The catch-all messages of parseNetwork and the importers: an exception nobody meant to
// throw reached the boundary. The input is refused, but the message asks for a bug report.
constexpr std::string_view kLoaderInternalError = "internal error while reading the file";
constexpr std::string_view kImportUnexpected = "import failed: ";

bool startsWith(const std::string& text, std::string_view prefix) { return text.rfind(prefix, 0) == 0; }

void checkDiagnostics(const std::vector<Diagnostic>& diagnostics, std::string_view catch_all) {
  if (diagnostics.empty()) throw InvariantViolation("input refused without a diagnostic");
  for (const Diagnostic& d : diagnostics) {
    if (d.what.empty()) throw InvariantViolation("diagnostic without a message: " + d.format());
    if (startsWith(d.what, catch_all)) throw InvariantViolation("unexpected exception: " + d.format());
  }
}

// parseNetwork plus the checks every answer must pass; the network when it validates.
LoadResult loadChecked(std::string_view text, const std::string& name) {
  LoadResult result = parseNetwork(text, name);
  if (result.ok()) {
    if (std::get<Network>(result.value).numBuses() == 0) throw InvariantViolation("accepted a network without buses");
  } else {
    checkDiagnostics(std::get<std::vector<Diagnostic>>(result.value), kLoaderInternalError);
  }
  return result;
}

// The bytes of the input in turn, zeros once they run out.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  [[nodiscard]] unsigned next() { return pos_ < bytes_.size() ? static_cast<unsigned char>(bytes_[pos_++]) : 0U; }
  [[nodiscard]] double unit() { return next() / 255.0; }  // in [0, 1]

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

std::string decimal(double value) { return std::to_string(value); }

// `cedplan design` on a loaded network, with the work bound of the target.
Outcome designLoaded(const LoadResult& loaded) {
  if (!loaded.ok()) return Outcome::Rejected;
  const Network& network = std::get<Network>(loaded.value);
  if (network.numBuses() > kDesignMaxBuses || network.numLines() > kDesignMaxLines) return Outcome::Skipped;

  DesignOptions options;
  options.search.time_limit = kDesignSearchTimeLimitS;
  options.search.threads = 1;
  if (!optionProblems(options).empty()) throw InvariantViolation("the default design options are refused");
  if (searchIsHopeless(network, options.search)) return Outcome::Skipped;
  const Design design = designConfiguration(network, options);
  if (!design.valid && designReason(network, design).empty()) throw InvariantViolation("invalid design without a reason");
  try {
    static_cast<void>(toJsonText(designReport(network, options, design)));
  } catch (const NumericalError&) {
    return Outcome::NumericalError;
  }
  return Outcome::Accepted;
}

}  // namespace

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::Accepted: return "accepted";
    case Outcome::Rejected: return "rejected";
    case Outcome::Skipped: return "skipped";
    case Outcome::NumericalError: return "numerical error";
  }
  return "?";
}

Outcome validateNetworkText(std::string_view bytes) {
  return loadChecked(bytes, kYamlName).ok() ? Outcome::Accepted : Outcome::Rejected;
}

Outcome importMatpowerText(std::string_view bytes) {
  const ImportResult imported = importMatpower(bytes, kMatpowerName, MatpowerImportOptions{});
  if (!imported.ok()) {
    checkDiagnostics(imported.errors, kImportUnexpected);
    return Outcome::Rejected;
  }
  const LoadResult loaded = parseNetwork(imported.yaml, "imported.yaml");
  if (!loaded.ok()) {
    std::string message = "an imported case does not load:";
    for (const Diagnostic& d : std::get<std::vector<Diagnostic>>(loaded.value)) message += "\n  " + d.format();
    throw InvariantViolation(message);
  }
  return Outcome::Accepted;
}

std::string decodeNetworkYaml(std::string_view bytes) {
  ByteReader in(bytes);
  const std::size_t buses = 2 + in.next() % (kDesignMaxBuses - 1);
  std::string yaml = "cedplan: 1\nname: decoded\nbuses:\n";
  for (std::size_t b = 1; b <= buses; ++b) {
    const unsigned kind = in.next() % 16;  // 1 in 16 infinite, 2 in 16 network, else inverter
    const bool network_bus = kind == 5 || kind == 6;
    yaml += "  - {id: " + std::to_string(b);
    if (kind == 7) {
      yaml += ", kind: infinite";
    } else {
      const double pg_max = network_bus ? 0.0 : 2.0 * in.unit();
      const double pg_min = network_bus ? 0.0 : -2.0 * in.unit();
      yaml += network_bus ? std::string(", kind: network") : ", kind: inverter, R: " + decimal(0.05 + in.unit());
      yaml += ", D_load: " + decimal(0.001 + 0.1 * in.unit()) + ", pg_min: " + decimal(pg_min) +
              ", pg_max: " + decimal(pg_max);
    }
    yaml += ", pl_max: " + decimal(3.0 * in.unit()) + "}\n";
  }
  yaml += "lines:\n";
  const auto line = [&](std::size_t from, std::size_t to) {
    const double susceptance = 0.5 + 20.0 * in.unit();
    yaml += "  - {from: " + std::to_string(from) + ", to: " + std::to_string(to) + ", B: " + decimal(susceptance) +
            ", pmax: " + decimal(susceptance * (0.02 + 0.95 * in.unit())) + "}\n";
  };
  for (std::size_t b = 2; b <= buses; ++b) line(1 + in.next() % (b - 1), b);
  const std::size_t chords = in.next() % 5;
  for (std::size_t c = 0; c < chords; ++c) {
    const std::size_t from = 1 + in.next() % buses;
    const std::size_t to = 1 + (from + in.next() % (buses - 1)) % buses;  // never `from`
    line(from, to);
  }
  return yaml;
}

Outcome designNetworkInput(std::string_view bytes) {
  LoadResult loaded = loadChecked(bytes, kYamlName);
  if (!loaded.ok()) loaded = loadChecked(decodeNetworkYaml(bytes), "decoded.yaml");
  return designLoaded(loaded);
}

}  // namespace cedplan::fuzzing
