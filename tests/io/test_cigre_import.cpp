// CIGRE MV/LV importer: counts and line parameters checked by hand against the CSV tables.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "cedplan/io/importers.hpp"
#include "cedplan/io/network_loader.hpp"
#include "support/json_schema.hpp"

namespace {

using cedplan::BusKind;
using cedplan::CigreImportOptions;
using cedplan::ImportResult;
using cedplan::Network;

std::filesystem::path cigreDir(const std::string& which) {
  const std::filesystem::path dir = cedplan::testing::sourcePath("../shared/cases/cigre/" + which);
  INFO("the shared CIGRE tables must be at " << dir.string());
  REQUIRE(std::filesystem::is_directory(dir));
  return dir;
}

Network loaded(const ImportResult& r) {
  for (const auto& d : r.errors) UNSCOPED_INFO(d.format());
  REQUIRE(r.ok());
  const cedplan::LoadResult load = cedplan::parseNetwork(r.yaml, "imported.yaml");
  if (!load.ok()) {
    for (const auto& d : std::get<std::vector<cedplan::Diagnostic>>(load.value)) UNSCOPED_INFO(d.format());
  }
  REQUIRE(load.ok());
  return std::get<Network>(load.value);
}

const cedplan::Line& line(const Network& n, const std::string& id) {
  const auto l = n.findLine(id);
  INFO("line " << id);
  REQUIRE(l.has_value());
  return n.line(*l);
}

const cedplan::Bus& bus(const Network& n, const std::string& id) {
  const auto b = n.findBus(id);
  INFO("bus " << id);
  REQUIRE(b.has_value());
  return n.bus(*b);
}

}  // namespace

TEST_CASE("CIGRE MV and LV import to files that load, under every option", "[import][cigre]") {
  for (const char* which : {"mv", "lv"}) {
    for (const bool all : {false, true}) {
      CigreImportOptions options;
      options.common.include_out_of_service = all;
      options.common.slack_as_infinite = all;
      INFO(which << " all=" << all);
      loaded(cedplan::importCigreDirectory(cigreDir(which), options));
    }
  }
}

TEST_CASE("CIGRE MV by hand", "[import][cigre]") {
  const ImportResult r = cedplan::importCigreDirectory(cigreDir("mv"), {});
  const Network n = loaded(r);
  CHECK(n.numBuses() == 15);
  CHECK(n.numLines() == 14);  // 12 normally closed lines + 2 transformers
  CHECK(n.isRadial());
  CHECK(r.summary.skipped_out_of_service == 3);  // S1, S2, S3 open
  // lines.csv: Line 1-2, 2.82 km CABLE_CIGRE_MV x = 0.716 ohm/km, max_i_ka 0.145; Z_base = 20^2/1 ohm
  CHECK(line(n, "1-2").susceptance == Approx(400.0 / (0.716 * 2.82)));
  CHECK(line(n, "1-2").pmax == Approx(std::sqrt(3.0) * 20.0 * 0.145));
  // Line 12-13, 4.89 km OHL_CIGRE_MV x = 0.366, max_i_ka 0.195
  CHECK(line(n, "12-13").susceptance == Approx(400.0 / (0.366 * 4.89)));
  CHECK(line(n, "12-13").pmax == Approx(std::sqrt(3.0) * 20.0 * 0.195));
  // transformers.csv: Trafo 0-1, 25 MVA, vk 12.00107 %, vkr 0.16 %
  const double x_trafo = std::sqrt(12.00107 * 12.00107 - 0.16 * 0.16) / 100.0 / 25.0;
  CHECK(line(n, "0-1").susceptance == Approx(1.0 / x_trafo));
  CHECK(line(n, "0-1").pmax == Approx(25.0));
  // loads.csv: R1 14.994 + CI1 4.845 MW at bus 1
  CHECK(bus(n, "1").kind == BusKind::Network);
  CHECK(bus(n, "1").pl_max == Approx(19.839));
  // der.csv (variant all) at bus 5: PV 5 0.03, fuel cell 0.033, Battery 1 [-0.6, 0.6]
  CHECK(bus(n, "5").kind == BusKind::Inverter);
  CHECK(bus(n, "5").pg_min == Approx(-0.6));
  CHECK(bus(n, "5").pg_max == Approx(0.663));
  // external grid at bus 0 without --slack-as-infinite: +-(25 + 25) MVA of its transformers
  CHECK(bus(n, "0").kind == BusKind::Inverter);
  CHECK(bus(n, "0").pg_max == Approx(50.0));

  CigreImportOptions options;
  options.common.include_out_of_service = true;
  options.common.slack_as_infinite = true;
  options.der = cedplan::CigreDerVariant::PvWind;
  const ImportResult meshed = cedplan::importCigreDirectory(cigreDir("mv"), options);
  const Network m = loaded(meshed);
  CHECK(m.numLines() == 17);
  CHECK(meshed.summary.infinite_bus == "0");
  // Line 14-8, 2 km OHL: open switch S1 closed by --include-out-of-service
  CHECK(line(m, "14-8").susceptance == Approx(400.0 / (0.366 * 2.0)));
  CHECK(bus(m, "5").pg_min == 0.0);  // pv_wind: PV 5 only
  CHECK(bus(m, "5").pg_max == Approx(0.03));

  options.der = cedplan::CigreDerVariant::None;
  CHECK(bus(loaded(cedplan::importCigreDirectory(cigreDir("mv"), options)), "5").kind == BusKind::Network);
}

TEST_CASE("CIGRE LV by hand", "[import][cigre]") {
  const ImportResult r = cedplan::importCigreDirectory(cigreDir("lv"), {});
  const Network n = loaded(r);
  CHECK(n.numBuses() == 41);  // 44 minus R0, I0, C0 merged into bus 0 by closed couplers
  CHECK(n.numLines() == 40);  // 37 lines + 3 transformers
  CHECK(n.isRadial());
  CHECK_FALSE(n.findBus("R0").has_value());
  // Line R1-R2: 0.035 km UG1 x = 0.0832 ohm/km, max_i_ka 1.0; Z_base = 0.4^2/1 ohm
  CHECK(line(n, "R1-R2").susceptance == Approx(0.16 / (0.0832 * 0.035)));
  CHECK(line(n, "R1-R2").pmax == Approx(std::sqrt(3.0) * 0.4));
  // Line C11-C12: 0.03 km OH3 x = 0.3343
  CHECK(line(n, "C11-C12").susceptance == Approx(0.16 / (0.3343 * 0.03)));
  // Trafo R0-R1 (now 0-R1): 0.5 MVA, vk 4.123106 %, vkr 1 %
  const double x_trafo = std::sqrt(4.123106 * 4.123106 - 1.0) / 100.0 / 0.5;
  CHECK(line(n, "0-R1").susceptance == Approx(1.0 / x_trafo));
  CHECK(line(n, "0-R1").pmax == Approx(0.5));
  // loads.csv: Load R1 0.19 MW
  CHECK(bus(n, "R1").pl_max == Approx(0.19));
  CHECK(bus(n, "R1").kind == BusKind::Network);
  CHECK(r.summary.inverters == 1);  // the external grid only: LV has no DER
}

TEST_CASE("a missing CIGRE folder or table is a diagnostic", "[import][cigre]") {
  const ImportResult r = cedplan::importCigreDirectory(cigreDir("mv") / "nothing-here", {});
  REQUIRE_FALSE(r.ok());
  CHECK(r.errors.front().what == "not a directory");
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / "cedplan-empty-cigre";
  std::filesystem::create_directories(empty);
  const ImportResult missing = cedplan::importCigreDirectory(empty, {});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.errors.front().file.ends_with("buses.csv"));
  CigreImportOptions bad;
  bad.base_mva = 0.0;
  CHECK(cedplan::importCigreDirectory(cigreDir("mv"), bad).errors.front().key == "--base-mva");
}
