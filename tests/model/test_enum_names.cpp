// The one name table of each enum (model/enum_names.hpp): every enumerator named once, names
// distinct, parse(print(x)) == x. `last` is the enum's last enumerator: a new enumerator
// added without a name makes the table shorter than last + 1 and fails here.
#include <catch2/catch.hpp>
#include <set>
#include <string>

#include "cedplan/analysis/audit.hpp"
#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/flow_relaxation.hpp"
#include "cedplan/analysis/remedies.hpp"
#include "cedplan/io/importers.hpp"
#include "cedplan/model/scenario_range.hpp"
#include "cedplan/report/network_diagram.hpp"
#include "cedplan/simulation/equilibrium.hpp"
#include "cedplan/simulation/main_job.hpp"

using namespace cedplan;

namespace {

template <NamedEnum E>
void checkTable(E last, std::initializer_list<const char*> names) {
  const auto& entries = EnumNames<E>::entries;
  INFO("enum with first name " << entries.front().name);
  REQUIRE(entries.size() == static_cast<std::size_t>(last) + 1);
  REQUIRE(entries.size() == names.size());
  std::set<std::string> seen;
  std::size_t i = 0;
  for (const char* expected : names) {
    const E value = static_cast<E>(i);
    CHECK(std::string(toString(value)) == expected);  // the printed names are part of the JSON contract
    CHECK(parseEnum<E>(expected) == value);
    CHECK(seen.insert(expected).second);
    ++i;
  }
  CHECK_FALSE(parseEnum<E>("no such name").has_value());
  CHECK_FALSE(parseEnum<E>("").has_value());
}

}  // namespace

TEST_CASE("every named enum has exactly one name per value, parsed back to it", "[enum-names]") {
  checkTable(BusKind::Infinite, {"inverter", "network", "infinite"});
  checkTable(ScenarioInput::Pload, {"pref", "pload"});
  checkTable(ProgressStage::Audit, {"search", "rating", "verify", "batch", "audit"});
  checkTable(BoundMethod::Kvl, {"faithful", "tightened", "lp", "kvl"});
  checkTable(ContingencyMode::N1, {"none", "n-1"});
  checkTable(RangeLoadabilityMethod::Search, {"infinite_bus", "tree", "enumeration", "search"});
  checkTable(SearchMode::Minimal, {"all", "irreducible", "minimal"});
  checkTable(SearchStop::Interrupted, {"none", "time_limit", "work_budget", "memory_cap", "interrupted"});
  checkTable(Placement::Symmetric, {"asymmetric", "symmetric"});
  checkTable(PlacementPolicy::Symmetric, {"auto", "asymmetric", "symmetric"});
  checkTable(KeySource::Search, {"given", "search"});
  checkTable(DesignCheckId::KeyLinesDeployable,
             {"theorem_5_1", "definition_6_6", "definition_6_7", "pmax_below_capacity", "key_lines_deployable"});
  checkTable(LpStatus::Failed, {"optimal", "unbounded", "infeasible", "failed"});
  checkTable(CigreDerVariant::All, {"none", "pv_wind", "all"});
  checkTable(EquilibriumStatus::OutsidePrincipalRegion, {"converged", "no_convergence", "outside_principal_region"});
  checkTable(SimulationStatus::Stopped,
             {"ok", "invalid_input", "no_initial_equilibrium", "integrator_failure", "non_finite", "stopped"});
  checkTable(BoundsStatus::Stopped, {"ok", "unbounded_cycle", "infeasible", "stopped"});
  checkTable(StopCause::Interrupted, {"none", "time_limit", "interrupted"});
  checkTable(ScenarioOrigin::Sample, {"file", "stress", "sample"});
  checkTable(Synchronization::Inconclusive, {"synchronized", "lost", "resynchronized", "inconclusive"});
  checkTable(LimitAt::To, {"both", "from", "to"});
  checkTable(ExtensionOutcome::BeyondCap, {"not_needed", "off", "settled", "slipped", "not_converging",
                                           "no_steady_state", "cap_reached", "beyond_cap"});
  checkTable(Verdict::Interrupted, {"valid", "needs_larger_ced_rating", "invalid", "interrupted"});
  checkTable(DiagramBusKind::Infinite, {"inverter", "storage", "load", "passive", "infinite"});
  checkTable(RemedyKind::AddCedInverter, {"rate_ced_inverter", "rate_droop_inverter", "change_placement",
                                          "uprate_line", "narrow_range", "add_ced_inverter"});
  checkTable(RangeQuantity::PlMax, {"pg_min", "pg_max", "pl_max"});
}

TEST_CASE("enumChoices lists the names in order, for messages and help", "[enum-names]") {
  CHECK(enumChoices<BoundMethod>() == "faithful, tightened, lp, kvl");
  CHECK(enumChoices<SearchStop>("|") == "none|time_limit|work_budget|memory_cap|interrupted");
}
