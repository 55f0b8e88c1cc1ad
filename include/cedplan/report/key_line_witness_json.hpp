#pragma once
// The `witnesses` block of `search` (and design) JSON: the nonlinear witness of each key line
// (simulation/key_line_witness.hpp).
#include <optional>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "cedplan/model/network.hpp"
#include "cedplan/simulation/key_line_witness.hpp"

namespace cedplan {

// One object per line of `lines`, in that order: {line, found, needed, flow, loading,
// others_max_loading, most_loaded_other, point} (flow .. point only when found; point only when
// needed). `witnesses` holds one entry per line of the network.
[[nodiscard]] nlohmann::ordered_json keyLineWitnessesJson(const Network& network,
                                                          std::span<const std::optional<KeyLineWitness>> witnesses,
                                                          const std::vector<LineIndex>& lines);

}  // namespace cedplan
