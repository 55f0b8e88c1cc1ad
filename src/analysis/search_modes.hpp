#pragma once
// Private: the scalable modes of searchKeyLineSets (key_line_search.cpp dispatches).
#include "cedplan/analysis/key_line_search.hpp"

namespace cedplan::search {

[[nodiscard]] SearchResult searchMinimal(const Network& network, const SearchOptions& options);
[[nodiscard]] KeyLineSet forcedKeyLinesOf(const Network& network, const SearchOptions& options);
[[nodiscard]] SearchResult searchIrreducible(const Network& network, const SearchOptions& options);

}  // namespace cedplan::search
