// MATPOWER importer: every shared case imports to a file the loader accepts; numbers spot-checked
// by hand against the .m files (the source row is quoted next to each check); parser robustness.
#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <string>

#include "cedplan/io/importers.hpp"
#include "cedplan/io/network_loader.hpp"
#include "support/json_schema.hpp"

namespace {

using cedplan::BusKind;
using cedplan::ImportResult;
using cedplan::MatpowerImportOptions;
using cedplan::Network;

std::filesystem::path casesDir() {
  const std::filesystem::path dir = cedplan::testing::sourcePath("../shared/cases/matpower");
  INFO("the shared MATPOWER cases must be at " << dir.string());
  REQUIRE(std::filesystem::is_directory(dir));
  return dir;
}

std::string errorsOf(const ImportResult& r) {
  std::string text;
  for (const auto& d : r.errors) text += d.format() + "\n";
  return text;
}

Network loaded(const ImportResult& r) {
  INFO(errorsOf(r));
  REQUIRE(r.ok());
  const cedplan::LoadResult load = cedplan::parseNetwork(r.yaml, "imported.yaml");
  if (!load.ok()) {
    for (const auto& d : std::get<std::vector<cedplan::Diagnostic>>(load.value)) UNSCOPED_INFO(d.format());
  }
  REQUIRE(load.ok());
  return std::get<Network>(load.value);
}

ImportResult importCase(const std::string& name, const MatpowerImportOptions& options = {}) {
  return cedplan::importMatpowerFile(casesDir() / name, options);
}

const cedplan::Bus& bus(const Network& n, const std::string& id) {
  const auto b = n.findBus(id);
  INFO("bus " << id);
  REQUIRE(b.has_value());
  return n.bus(*b);
}

const cedplan::Line& line(const Network& n, const std::string& id) {
  const auto l = n.findLine(id);
  INFO("line " << id);
  REQUIRE(l.has_value());
  return n.line(*l);
}

ImportResult importText(const std::string& text, const MatpowerImportOptions& options = {}) {
  return cedplan::importMatpower(text, "t.m", options);
}

// A small well-formed case; tests append or replace rows.
std::string smallCase(const std::string& branches, const std::string& gens = "1 0 0 0 0 1 100 1 50 -10;") {
  return "function mpc = t\nmpc.baseMVA = 100;\nmpc.bus = [\n"
         "1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;\n2 1 40 0 0 0 1 1 0 230 1 1.1 0.9;\n3 2 0 0 0 0 1 1 0 230 1 1.1 0.9;\n];\n"
         "mpc.gen = [" + gens + "];\nmpc.branch = [\n" + branches + "\n];\n";
}

}  // namespace

TEST_CASE("every shared MATPOWER case imports to a file that loads with zero diagnostics", "[import]") {
  std::size_t cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(casesDir())) {
    if (entry.path().extension() != ".m") continue;
    ++cases;
    INFO(entry.path().filename().string());
    MatpowerImportOptions plain;
    MatpowerImportOptions all;
    all.common.include_out_of_service = true;
    all.common.slack_as_infinite = true;
    all.common.load_range = 1.5;
    all.voltage_from_case = true;
    for (const MatpowerImportOptions& options : {plain, all}) {
      const ImportResult r = cedplan::importMatpowerFile(entry.path(), options);
      const Network n = loaded(r);
      CHECK(n.numBuses() == r.summary.buses);
      CHECK(n.numLines() == r.summary.lines);
      CHECK(r.yaml.starts_with("# Imported by cedplan import matpower from "));
    }
  }
  CHECK(cases == 14);
}

TEST_CASE("case1354pegase and case2383wp import in well under a second", "[import]") {
  for (const char* name : {"case1354pegase.m", "case2383wp.m"}) {
    const auto start = std::chrono::steady_clock::now();
    const ImportResult r = importCase(name);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO(name << " took " << seconds << " s");
    REQUIRE(r.ok());
    if (!CEDPLAN_SANITIZED_BUILD) CHECK(seconds < 0.5);  // instrumented code runs several times slower
  }
  CHECK(importCase("case1354pegase.m").summary.parallel_absorbed == 281);
  CHECK(importCase("case2383wp.m").summary.parallel_absorbed == 10);
}

TEST_CASE("case5 by hand", "[import]") {
  const Network n = loaded(importCase("case5.m"));
  CHECK(n.numBuses() == 5);
  CHECK(n.numLines() == 6);
  // 1 2 0.00281 0.0281 0.00712 400 400 400 0 0 1 -360 360;  baseMVA = 100
  CHECK(line(n, "1-2").susceptance == Approx(1.0 / 0.0281));
  CHECK(line(n, "1-2").pmax == Approx(4.0));
  // 1 4 0.00304 0.0304 0.00658 0 0 0 0 0 1 -360 360;  rateA = 0 -> 0.9 C
  CHECK(line(n, "1-4").susceptance == Approx(1.0 / 0.0304));
  CHECK(line(n, "1-4").pmax == Approx(0.9 / 0.0304));
  // gen rows 1 40 ... Pmax 40 Pmin 0 and 1 170 ... Pmax 170 Pmin 0: summed at bus 1
  CHECK(bus(n, "1").kind == BusKind::Inverter);
  CHECK(bus(n, "1").pg_min == 0.0);
  CHECK(bus(n, "1").pg_max == Approx(2.1));
  CHECK(bus(n, "1").droop_gain == Approx(cedplan::kImportDroopGain));
  // bus 2: 2 1 300 98.61 ... no generator -> network, pl_max = 300/100
  CHECK(bus(n, "2").kind == BusKind::Network);
  CHECK(bus(n, "2").pl_max == Approx(3.0));
  CHECK(bus(n, "2").load_damping == Approx(cedplan::kImportNetworkLoadDamping));
  // bus 4 (type 3, Pd 400) with gen Pmax 200
  CHECK(bus(n, "4").kind == BusKind::Inverter);
  CHECK(bus(n, "4").pg_max == Approx(2.0));
  CHECK(bus(n, "4").pl_max == Approx(4.0));

  MatpowerImportOptions options;
  options.common.slack_as_infinite = true;
  options.common.load_range = 1.5;
  const ImportResult r = importCase("case5.m", options);
  const Network m = loaded(r);
  CHECK(bus(m, "4").kind == BusKind::Infinite);
  CHECK(bus(m, "4").pl_max == Approx(6.0));  // 400 * 1.5 / 100
  CHECK(bus(m, "2").pl_max == Approx(4.5));  // 300 * 1.5 / 100
  CHECK(r.summary.infinite_bus == "4");
  CHECK(r.yaml.find("load_range = 1.5") != std::string::npos);
}

TEST_CASE("case9 by hand", "[import]") {
  const Network n = loaded(importCase("case9.m"));
  CHECK(n.numBuses() == 9);
  CHECK(n.numLines() == 9);
  // 1 4 0 0.0576 0 250 250 250 0 0 1 -360 360;
  CHECK(line(n, "1-4").susceptance == Approx(1.0 / 0.0576));
  CHECK(line(n, "1-4").pmax == Approx(2.5));
  // 5 6 0.039 0.17 0.358 150 150 150 0 0 1 -360 360;
  CHECK(line(n, "5-6").susceptance == Approx(1.0 / 0.17));
  CHECK(line(n, "5-6").pmax == Approx(1.5));
  // 8 2 0 0.0625 0 250 ...: direction of the file kept
  CHECK(line(n, "8-2").pmax == Approx(2.5));
  // gen 1 72.3 27.03 300 -300 1.04 100 1 250 10 ...
  CHECK(bus(n, "1").kind == BusKind::Inverter);
  CHECK(bus(n, "1").pg_min == Approx(0.1));
  CHECK(bus(n, "1").pg_max == Approx(2.5));
  // 5 1 90 30 ... -> network, pl_max 0.9
  CHECK(bus(n, "5").kind == BusKind::Network);
  CHECK(bus(n, "5").pl_max == Approx(0.9));
  CHECK(bus(n, "5").pg_max == 0.0);
}

TEST_CASE("case14 by hand: transformer taps folded into B", "[import]") {
  const Network n = loaded(importCase("case14.m"));
  CHECK(n.numBuses() == 14);
  CHECK(n.numLines() == 20);
  // 4 7 0 0.20912 0 0 0 0 0.978 0 1 -360 360;
  CHECK(line(n, "4-7").susceptance == Approx(1.0 / (0.20912 * 0.978)));
  CHECK(line(n, "4-7").pmax == Approx(0.9 / (0.20912 * 0.978)));
  // 5 6 0 0.25202 0 0 0 0 0.932 0 1 -360 360;
  CHECK(line(n, "5-6").susceptance == Approx(1.0 / (0.25202 * 0.932)));
  CHECK(bus(n, "1").kind == BusKind::Inverter);   // type 3 with a generator
  CHECK(bus(n, "14").kind == BusKind::Network);   // Pd 14.9
  CHECK(bus(n, "14").pl_max == Approx(0.149));
}

TEST_CASE("case33bw by hand: ohm/kW units, tie lines with --include-out-of-service", "[import]") {
  const ImportResult plain = importCase("case33bw.m");
  const Network n = loaded(plain);
  CHECK(n.numBuses() == 33);
  CHECK(n.numLines() == 32);
  CHECK(n.isRadial());
  CHECK(plain.summary.skipped_out_of_service == 5);
  const double z_base = 12.66 * 12.66 / 10.0;  // (baseKV)^2 / baseMVA, ohm
  // 1 2 0.0922 0.0470 0 0 0 0 0 0 1 -360 360;  (x in ohms)
  CHECK(line(n, "1-2").susceptance == Approx(z_base / 0.0470));
  // 2 1 100 60 ...: 100 kW on a 10 MVA base
  CHECK(bus(n, "2").pl_max == Approx(0.01));
  // 32 1 210 100 ...
  CHECK(bus(n, "32").pl_max == Approx(0.021));
  // gen 1 0 0 10 -10 1 100 1 10 0 ...
  CHECK(bus(n, "1").kind == BusKind::Inverter);
  CHECK(bus(n, "1").pg_max == Approx(1.0));
  CHECK_FALSE(n.findLine("21-8").has_value());

  MatpowerImportOptions options;
  options.common.include_out_of_service = true;
  options.common.slack_as_infinite = true;
  const Network m = loaded(importCase("case33bw.m", options));
  CHECK(m.numLines() == 37);
  // 21 8 2.0000 2.0000 0 0 0 0 0 0 0 -360 360;  (status 0 tie line)
  CHECK(line(m, "21-8").susceptance == Approx(z_base / 2.0));
  CHECK(line(m, "21-8").pmax == Approx(0.9 * z_base / 2.0));
  CHECK(bus(m, "1").kind == BusKind::Infinite);
}

TEST_CASE("case118 by hand: 7 parallel merges", "[import]") {
  const ImportResult r = importCase("case118.m");
  const Network n = loaded(r);
  CHECK(n.numBuses() == 118);
  CHECK(n.numLines() == 186 - 7);
  CHECK(r.summary.parallel_groups == 7);
  CHECK(r.summary.parallel_absorbed == 7);
  // 77 80 0.017 0.0485 0.0472 0 ... and 77 80 0.0294 0.105 0.0228 0 ...: B summed, both unrated
  const double b = 1.0 / 0.0485 + 1.0 / 0.105;
  CHECK(line(n, "77-80").susceptance == Approx(b));
  CHECK(line(n, "77-80").pmax == Approx(0.9 * b));
  // 42 49 0.0715 0.323 0.086 0 ... twice
  CHECK(line(n, "42-49").susceptance == Approx(2.0 / 0.323));
  CHECK(r.yaml.find("2 parallel branches merged") != std::string::npos);
  // 1 2 51 27 ... with gen 1 0 0 15 -5 0.955 100 1 100 0 ...
  CHECK(bus(n, "1").kind == BusKind::Inverter);
  CHECK(bus(n, "1").pg_max == Approx(1.0));
  CHECK(bus(n, "1").pl_max == Approx(0.51));
  // slack 69: 69 3 0 0 ... gen Pmax 805.2
  CHECK(bus(n, "69").pg_max == Approx(8.052));
}

TEST_CASE("case300 by hand: 1201-120 (x < 0) combined in series through bus 1201", "[import]") {
  const ImportResult r = importCase("case300.m");
  const Network n = loaded(r);
  CHECK(r.summary.series_eliminated == 1);
  CHECK(n.numBuses() == 299);
  CHECK_FALSE(n.findBus("1201").has_value());
  // 118 1201 0 0.6163 0 0 ... and 1201 120 0 -0.3697 0 0 ...
  const double x = 0.6163 - 0.3697;
  CHECK(line(n, "118-120").susceptance == Approx(1.0 / x));
  CHECK(line(n, "118-120").pmax == Approx(0.9 / x));
  CHECK(r.yaml.find("through passive bus 1201") != std::string::npos);
  bool reported = false;
  for (const auto& note : r.notes) reported = reported || note.text.find("bus 1201 eliminated") != std::string::npos;
  CHECK(reported);
  // 51 1 -5 5 ...: negative Pd -> constant injection 0.05
  CHECK(bus(n, "51").kind == BusKind::Network);
  CHECK(bus(n, "51").pg_min == Approx(0.05));
  CHECK(bus(n, "51").pg_max == Approx(0.05));
  CHECK(bus(n, "51").pl_max == 0.0);
  MatpowerImportOptions options;
  options.common.slack_as_infinite = true;
  CHECK(importCase("case300.m", options).summary.infinite_bus == "7049");
}

TEST_CASE("the parser reads MATLAB syntax variants", "[import][parser]") {
  const std::string text =
      "function mpc = variants\n%{\nblock comment mpc.bus = [\n%}\nmpc.version = '2';\n"
      "mpc.baseMVA = 100; % comment\n"
      "mpc.bus = [1, 3, 0, 0, 0, 0, 1, 1, 0, 230, 1, 1.1, 0.9, 99; 2 1 50 0 0 0 1 1 0 230 1 1.1 0.9 99\n"
      "  3 2 1e1 0 0 0 1 1 0 230 1 1.1 0.9 99 % extra column kept out\n];\n"
      "mpc.gen = [\n 3 0 0 0 0 1 100 1 ...\n 40 0;\n 2 0 0 Inf -Inf 1 100 0 10 0;\n];\n"
      "mpc.branch = [1 2 0 0.1 0 0 0 0 0 0 1; 2 3 0 0.2 0 -0 0 0 0 0 1];\n"
      "mpc.gencost = [2 0 0 2 1 0];\nmpc.bus_name = {'a'; 'b'; 'c'};\n";
  const ImportResult r = importText(text);
  const Network n = loaded(r);
  CHECK(n.numBuses() == 3);
  CHECK(bus(n, "3").kind == BusKind::Inverter);
  CHECK(bus(n, "3").pg_max == Approx(0.4));
  CHECK(bus(n, "3").pl_max == Approx(0.1));
  CHECK(bus(n, "2").kind == BusKind::Network);  // its generator has status 0
  CHECK(line(n, "2-3").susceptance == Approx(5.0));
}

TEST_CASE("malformed MATPOWER input is reported at file:line:column", "[import][parser]") {
  struct Bad {
    std::string text;
    int line;
    int column;
    std::string what;
  };
  const std::string head = "function mpc = t\nmpc.baseMVA = 100;\n";
  const Bad cases[] = {
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;\n2 1 abc 0 0 0 1 1 0 230 1 1.1 0.9];", 4, 5, "unexpected 'abc'"},
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;\n2 1 0 0];", 4, 1, "has 4 columns"},
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9;\n", 3, 11, "never closed"},
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9 ]);", 3, 45, "unbalanced ')'"},
      {head + "mpc.version = 'abc;\n", 3, 15, "unterminated string"},
      {head + "mpc.bus = [1 3 1.2.3 0 0 0 1 1 0 230 1 1.1 0.9];", 3, 16, "malformed number"},
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9];\nmpc.bus(:, 3) = 2 * mpc.bus(:, 3);", 4, 1,
       "unsupported change of mpc.bus"},
      {"function mpc = t\nmpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9];\nmpc.gen = [];\nmpc.branch = [];", 0, 0,
       "mpc.baseMVA is missing"},
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9];\nmpc.gen = [];\nmpc.branch = [1 7 0 0.1 0 0 0 0 0 0 1];", 5,
       17, "branch end 7 is not a bus"},
      {head + "mpc.bus = [1 3 0 0 0 0 1 1 0 230 1 1.1 0.9];\nmpc.gen = [1 0 0 0 0 1 100 1 5 9];\nmpc.branch = [];", 4,
       32, "Pmin = 9 exceeds Pmax = 5"},
      {head + "mpc.bus = [1 3 \x01 0];", 3, 16, "unexpected byte 0x1"},
  };
  for (const Bad& bad : cases) {
    INFO(bad.text);
    const ImportResult r = importText(bad.text);
    REQUIRE_FALSE(r.ok());
    INFO(r.errors.front().format());
    CHECK(r.errors.front().file == "t.m");
    CHECK(r.errors.front().line == bad.line);
    CHECK(r.errors.front().column == bad.column);
    CHECK(r.errors.front().what.find(bad.what) != std::string::npos);
    CHECK(r.yaml.empty());
  }
}

TEST_CASE("a non-positive x that cannot be combined in series is refused with the reason", "[import]") {
  // bus 3 has a generator, bus 2 a load: neither end of 2-3 is passive.
  const ImportResult r = importText(smallCase("1 2 0 0.1 0 0 0 0 0 0 1;\n2 3 0 -0.05 0 0 0 0 0 0 1;"));
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors.front().line == 11);  // the row of 2-3
  CHECK(r.errors.front().key == "mpc.branch(2,:)");
  CHECK(r.errors.front().what.find("x = -0.05 <= 0") != std::string::npos);
  CHECK(r.errors.front().expected.find("bus 2 is not passive") != std::string::npos);
}

TEST_CASE("a rating at or above capacity is clamped to a fraction of C and reported", "[import]") {
  // 1 2 x = 0.5 -> C = 2; rateA = 300 MVA = 3 p.u. >= C
  const ImportResult r = importText(smallCase("1 2 0 0.5 0 300 0 0 0 0 1;\n2 3 0 0.1 0 50 0 0 0 0 1;"));
  const Network n = loaded(r);
  CHECK(r.summary.clamped_lines == 1);
  CHECK(line(n, "1-2").pmax == Approx(0.95 * 2.0));
  CHECK(line(n, "2-3").pmax == Approx(0.5));
  CHECK(r.yaml.find("rating 3 p.u. >= C = 2") != std::string::npos);
}

TEST_CASE("parallel branches: B summed, no circuit above its own limit", "[import]") {
  // B_1 = 10, pmax_1 = 1 (ratio 0.1); B_2 = 5, pmax_2 = 1 (ratio 0.2): pmax = 15 * 0.1
  const ImportResult r = importText(
      smallCase("1 2 0 0.1 0 100 0 0 0 0 1;\n2 1 0 0.2 0 100 0 0 0 0 1;\n2 3 0 0.1 0 50 0 0 0 0 1;"));
  const Network n = loaded(r);
  CHECK(n.numLines() == 2);
  CHECK(line(n, "1-2").susceptance == Approx(15.0));
  CHECK(line(n, "1-2").pmax == Approx(1.5));
}

TEST_CASE("islands left by out-of-service branches are dropped and reported", "[import]") {
  const ImportResult r = importText(smallCase("1 2 0 0.1 0 0 0 0 0 0 1;\n2 3 0 0.1 0 0 0 0 0 0 0;"));
  const Network n = loaded(r);
  CHECK(n.numBuses() == 2);
  CHECK(r.summary.dropped_buses == 1);
  CHECK_FALSE(n.findBus("3").has_value());
  MatpowerImportOptions options;
  options.common.include_out_of_service = true;
  CHECK(loaded(importText(smallCase("1 2 0 0.1 0 0 0 0 0 0 1;\n2 3 0 0.1 0 0 0 0 0 0 0;"), options)).numBuses() == 3);
}

TEST_CASE("invalid options are diagnostics naming the flag", "[import]") {
  MatpowerImportOptions options;
  options.common.load_range = -1.0;
  options.common.pmax_clamp_fraction = 1.0;
  const ImportResult r = importText(smallCase("1 2 0 0.1 0 0 0 0 0 0 1;\n2 3 0 0.1 0 0 0 0 0 0 1;"), options);
  REQUIRE(r.errors.size() == 2);
  CHECK(r.errors[0].key == "--load-range");
  CHECK(r.errors[1].key == "--pmax-clamp-fraction");
}

TEST_CASE("truncated case files never crash the importer", "[import][parser]") {
  const ImportResult whole = importCase("case9.m");
  REQUIRE(whole.ok());
  std::string text;
  {
    const std::filesystem::path path = casesDir() / "case9.m";
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (std::size_t cut = 0; cut < text.size(); cut += 37) {
    const ImportResult r = cedplan::importMatpower(std::string_view(text).substr(0, cut), "cut.m", {});
    if (r.ok()) {
      CHECK(cedplan::parseNetwork(r.yaml, "cut.yaml").ok());
    } else {
      CHECK_FALSE(r.errors.empty());
    }
  }
  CHECK_FALSE(cedplan::importMatpowerFile(casesDir() / "no_such_case.m", {}).ok());
}
