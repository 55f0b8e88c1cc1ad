#pragma once
// Tokens of the MATLAB/Octave subset that MATPOWER case files use: identifiers, numbers,
// strings, punctuation and line ends; '%' comments, '%{ ... %}' blocks and '...'
// continuations are consumed here. Throws InputError (one diagnostic) on bytes it cannot read.
#include <string>
#include <string_view>
#include <vector>

namespace cedplan::io::detail {

struct MatlabToken {
  enum class Kind { Identifier, Number, String, Punct, Newline };
  Kind kind = Kind::Punct;
  std::string_view text;  // view into the source text
  double number = 0.0;    // Kind::Number only
  int line = 0;           // 1-based
  int column = 0;         // 1-based, in bytes
};

[[nodiscard]] std::vector<MatlabToken> tokenizeMatlab(std::string_view text, const std::string& file);

}  // namespace cedplan::io::detail
