#pragma once
// The words of typed outcomes: search notes, design check details and reasons, verdict reasons.
// The library's results carry enums, indices and numbers; this is where they become the
// sentences of the JSON reports, the HTML page and the CLI summary (one text per outcome).
#include <string>
#include <vector>

#include "cedplan/analysis/design.hpp"
#include "cedplan/analysis/key_line_search.hpp"
#include "cedplan/model/network.hpp"
#include "cedplan/simulation/main_job.hpp"

namespace cedplan {

// "the work budget", "the time limit", "an interrupt", "the memory cap (N bytes of cores)".
// "1-2, 2-3, ...": line ids for a sentence, the first kListedLines of them and then a count.
inline constexpr std::size_t kListedLines = 20;
[[nodiscard]] std::string joinLineIds(const Network& network, const std::vector<LineIndex>& lines);

// Numbers in sentences: 7 significant digits; 4 decimals (powers in p.u.).
[[nodiscard]] std::string significant(double x);
[[nodiscard]] std::string fixed4(double x);

[[nodiscard]] std::string stopText(SearchStop stop, const SearchOptions& options);

// What the search's answer means for its test, and how it ended (the JSON `note`).
[[nodiscard]] std::string searchNote(const SearchOptions& options, const SearchResult& result);

// The detail sentence of one check of `design`.
[[nodiscard]] std::string checkDetail(const Network& network, const Design& design, const DesignCheck& check);

// Why `design` is not valid (empty when it is).
[[nodiscard]] std::string designReason(const Network& network, const Design& design);

// The design's search note (the proof without a search, when there was one).
[[nodiscard]] std::string designSearchNote(const DesignOptions& options, const Design& design);

// The scenarios the verification ran outside the declared range (--allow-outside-range), which
// are left out of the verdict: how many, how they fared under CED, and why they do not count
// (empty when there are none).
[[nodiscard]] std::string outsideRangeNote(const Verification& verification);

// One sentence per reason of the job's verdict, in order.
[[nodiscard]] std::vector<std::string> verdictReasons(const Network& network, const MainJob& job);

}  // namespace cedplan
