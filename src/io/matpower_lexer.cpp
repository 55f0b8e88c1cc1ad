#include "io/matpower_lexer.hpp"

#include <cctype>
#include <charconv>
#include <system_error>

#include "cedplan/io/diagnostic.hpp"

namespace cedplan::io::detail {

namespace {

bool isIdentifierStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool isIdentifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  std::vector<MatlabToken> run() {
    while (pos_ < text_.size()) step();
    return std::move(tokens_);
  }

 private:
  [[noreturn]] void fail(std::size_t at, std::string what, std::string expected) const {
    throw InputError({Diagnostic{file_, line_, static_cast<int>(at - line_start_) + 1, std::move(what), "",
                                 std::move(expected)}});
  }

  [[nodiscard]] std::string_view currentLine() const {
    const auto end = text_.find('\n', line_start_);
    return text_.substr(line_start_, end == std::string_view::npos ? std::string_view::npos : end - line_start_);
  }

  void newline() {
    ++pos_;
    ++line_;
    line_start_ = pos_;
  }

  void skipToLineEnd() {
    const auto end = text_.find('\n', pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end;
  }

  void push(MatlabToken::Kind kind, std::size_t start, std::size_t end, double number = 0.0) {
    tokens_.push_back({kind, text_.substr(start, end - start), number, line_,
                       static_cast<int>(start - line_start_) + 1});
  }

  [[nodiscard]] bool adjacentToValue(std::size_t at) const {
    if (tokens_.empty()) return false;
    const MatlabToken& last = tokens_.back();
    if (last.line != line_) return false;
    const std::size_t last_end = static_cast<std::size_t>(last.text.data() - text_.data()) + last.text.size();
    if (last_end != at) return false;
    if (last.kind == MatlabToken::Kind::Identifier || last.kind == MatlabToken::Kind::Number) return true;
    return last.kind == MatlabToken::Kind::Punct &&
           (last.text == ")" || last.text == "]" || last.text == "}" || last.text == "'");
  }

  // '%{' alone on a line opens a block comment that ends with '%}' alone on a line.
  void blockComment() {
    int depth = 0;
    while (pos_ < text_.size()) {
      const std::string_view line = trimmed(currentLine());
      if (line == "%{") ++depth;
      if (line == "%}") --depth;
      skipToLineEnd();
      if (pos_ < text_.size()) newline();
      if (depth == 0) return;
    }
  }

  void number(std::size_t start) {
    std::size_t end = start;
    while (end < text_.size() && isDigit(text_[end])) ++end;
    if (end < text_.size() && text_[end] == '.' && !(end + 1 < text_.size() && text_[end + 1] == '.')) {
      ++end;
      while (end < text_.size() && isDigit(text_[end])) ++end;
    }
    if (end < text_.size() && (text_[end] == 'e' || text_[end] == 'E')) {
      std::size_t exp = end + 1;
      if (exp < text_.size() && (text_[exp] == '+' || text_[exp] == '-')) ++exp;
      if (exp < text_.size() && isDigit(text_[exp])) {
        end = exp;
        while (end < text_.size() && isDigit(text_[end])) ++end;
      }
    }
    const bool second_point = end + 1 < text_.size() && text_[end] == '.' && isDigit(text_[end + 1]);
    if (end < text_.size() && (isIdentifierChar(text_[end]) || second_point)) {
      fail(start, "malformed number '" + std::string(text_.substr(start, end + 1 - start)) + "'",
           "a decimal number such as 12, -0.5 or 1.2e-3 (no complex or 'd' exponents)");
    }
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(text_.data() + start, text_.data() + end, value);
    if (ec == std::errc::result_out_of_range) {
      fail(start, "number '" + std::string(text_.substr(start, end - start)) + "' is out of range",
           "a finite double-precision number");
    }
    if (ec != std::errc() || ptr != text_.data() + end) {
      fail(start, "malformed number '" + std::string(text_.substr(start, end - start)) + "'", "a decimal number");
    }
    push(MatlabToken::Kind::Number, start, end, value);
    pos_ = end;
  }

  void quoted(std::size_t start, char quote) {
    std::size_t p = start + 1;
    while (true) {
      if (p >= text_.size() || text_[p] == '\n') fail(start, "unterminated string", std::string("a closing ") + quote);
      if (text_[p] == quote) {
        if (p + 1 < text_.size() && text_[p + 1] == quote) {
          p += 2;
          continue;
        }
        break;
      }
      if (quote == '"' && text_[p] == '\\') ++p;
      ++p;
    }
    push(MatlabToken::Kind::String, start, p + 1);
    pos_ = p + 1;
  }

  void step() {
    const char c = text_[pos_];
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      push(MatlabToken::Kind::Newline, pos_, pos_ + 1);
      newline();
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++pos_;
    } else if (c == '%') {
      if (pos_ == line_start_ + currentLine().find('%') && trimmed(currentLine()) == "%{") {
        blockComment();
      } else {
        skipToLineEnd();
      }
    } else if (text_.substr(pos_, 3) == "...") {
      skipToLineEnd();  // continuation: the line end does not end the statement
      if (pos_ < text_.size()) newline();
    } else if (isDigit(c) || (c == '.' && pos_ + 1 < text_.size() && isDigit(text_[pos_ + 1]))) {
      number(pos_);
    } else if (isIdentifierStart(c)) {
      std::size_t end = pos_;
      while (end < text_.size() && isIdentifierChar(text_[end])) ++end;
      push(MatlabToken::Kind::Identifier, pos_, end);
      pos_ = end;
    } else if (c == '\'' && !adjacentToValue(pos_)) {
      quoted(pos_, '\'');
    } else if (c == '"') {
      quoted(pos_, '"');
    } else if (byte >= 0x21 && byte <= 0x7e) {
      push(MatlabToken::Kind::Punct, pos_, pos_ + 1);
      ++pos_;
    } else {
      char hex[8];
      const auto [end, ec] = std::to_chars(hex, hex + sizeof hex, static_cast<unsigned>(byte), 16);
      (void)ec;
      fail(pos_, "unexpected byte 0x" + std::string(hex, end) + " outside comments and strings",
           "ASCII MATLAB/Octave text (non-ASCII only in '%' comments)");
    }
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
  std::vector<MatlabToken> tokens_;
};

}  // namespace

std::vector<MatlabToken> tokenizeMatlab(std::string_view text, const std::string& file) {
  return Lexer(text, file).run();
}

}  // namespace cedplan::io::detail
