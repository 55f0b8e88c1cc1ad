#pragma once
// JSON documents of `cedplan simulate` and `cedplan run` (SPEC §11).
#include <string>

#include <nlohmann/json.hpp>

#include "cedplan/analysis/design.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/simulation/control.hpp"
#include "cedplan/simulation/simulation_result.hpp"
#include "cedplan/simulation/verification.hpp"

namespace cedplan {

// One run: `control_label` is "ced" or "droop". With `series`, the stored samples are included.
[[nodiscard]] nlohmann::ordered_json simulationReport(const Network& network, const ControlConfiguration& control,
                                                      const Scenario& scenario, const SimulationResult& result,
                                                      const std::string& control_label, bool series);

// The main job: design, configuration, every scenario under CED and plain droop, and a verdict.
struct RunSummary {
  bool valid = false;                 // design valid and every CED run held, within rating
  std::vector<std::string> reasons;   // why not (empty when valid)
};
[[nodiscard]] RunSummary summarizeRun(const Network& network, const Design& design,
                                      const ControlConfiguration& control, const Verification& verification);

[[nodiscard]] nlohmann::ordered_json runReport(const Network& network, const DesignOptions& design_options,
                                               const Design& design, const ControlConfiguration& control,
                                               const Verification& verification, const RunSummary& summary,
                                               bool series);

}  // namespace cedplan
