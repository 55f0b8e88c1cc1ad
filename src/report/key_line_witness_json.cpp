#include "cedplan/report/key_line_witness_json.hpp"

#include "cedplan/report/json_report.hpp"

namespace cedplan {

nlohmann::ordered_json keyLineWitnessesJson(const Network& network,
                                            std::span<const std::optional<KeyLineWitness>> witnesses,
                                            const std::vector<LineIndex>& lines) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const LineIndex l : lines) {
    nlohmann::ordered_json row;
    row["line"] = network.line(l).id;
    const std::optional<KeyLineWitness>& w = witnesses[l.value()];
    row["found"] = w.has_value();
    row["needed"] = w && w->proves_needed;
    if (w) {
      row["flow"] = jsonNumber(w->flow, "witness flow");
      row["loading"] = jsonNumber(w->loading, "witness loading");
      row["others_max_loading"] = jsonNumber(w->others_loading, "witness others_max_loading");
      if (w->most_loaded_other) row["most_loaded_other"] = network.line(*w->most_loaded_other).id;
      if (w->proves_needed) row["point"] = injectionsJson(w->point);
    }
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace cedplan
