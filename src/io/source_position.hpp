#pragma once
// Positions in the input text and paths into the document, shared by the io stages.
#include <string>
#include <vector>

namespace cedplan::io::detail {

// 1-based line and column; 0:0 stands for "the whole file".
struct Position {
  int line = 0;
  int column = 0;
};

// A path into the document: mapping keys and sequence indices (as decimal text).
using DocumentPath = std::vector<std::string>;

// A problem found before the file's file name is attached.
struct LocatedProblem {
  Position position;
  std::string what;
  std::string key;
  std::string expected;
};

}  // namespace cedplan::io::detail
