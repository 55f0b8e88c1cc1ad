#include "io/plain_yaml_reader.hpp"

#include <yaml-cpp/emitterstyle.h>
#include <yaml-cpp/mark.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace cedplan::io::detail {

namespace {

// Deeper documents take yaml-cpp's path (and its nesting limit).
constexpr int kMaxDepth = 64;
// yaml-cpp's marks are ints.
constexpr std::size_t kMaxTextSize = 1u << 30;

// One line holding content: [begin, end) without the indentation and the trailing spaces.
struct ContentLine {
  std::size_t start = 0;  // offset of the line's first byte
  std::size_t begin = 0;
  std::size_t end = 0;
  int number = 0;  // 0-based, as yaml-cpp counts
  [[nodiscard]] int indent() const { return static_cast<int>(begin - start); }
};

// Raised inside the reader when the text leaves the subset; caught once in readPlainYaml.
struct OutsideSubset {};

bool isIndicator(char c) {
  switch (c) {
    case '-': case '?': case ':': case ',': case '[': case ']': case '{': case '}': case '#':
    case '&': case '*': case '!': case '|': case '>': case '\'': case '"': case '%': case '@': case '`':
      return true;
    default: return false;
  }
}

bool isFlowScalarChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '-' || c == '+' || c == ' ' || c == '/' || c == '(' || c == ')';
}

bool isFlowIndicator(char c) { return c == ',' || c == '[' || c == ']' || c == '{' || c == '}'; }

bool isNullText(std::string_view s) { return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL"; }

class PlainReader {
 public:
  PlainReader(std::string_view text, YAML::EventHandler& handler) : text_(text), handler_(handler) {}

  void read() {
    splitLines();
    if (lines_.empty()) throw OutsideSubset{};
    handler_.OnDocumentStart(markAt(lines_[0].begin));
    blockNode(-1);
    if (line_ != lines_.size()) throw OutsideSubset{};  // content left of the root's indentation
    handler_.OnDocumentEnd();
  }

 private:
  // Printable ASCII and '\n' only (no tabs, carriage returns, multi-byte characters); full-line
  // comments dropped; no document markers or directives.
  void splitLines() {
    if (text_.size() >= kMaxTextSize) throw OutsideSubset{};
    std::size_t start = 0;
    int number = 0;
    while (start < text_.size()) {
      std::size_t stop = text_.find('\n', start);
      if (stop == std::string_view::npos) stop = text_.size();
      std::size_t begin = start;
      while (begin < stop && text_[begin] == ' ') ++begin;
      std::size_t end = stop;
      while (end > begin && text_[end - 1] == ' ') --end;
      for (std::size_t i = begin; i < end; ++i) {
        const auto c = static_cast<unsigned char>(text_[i]);
        if (c < 0x20 || c >= 0x7F) throw OutsideSubset{};
      }
      if (begin < end && text_[begin] != '#') {
        const std::string_view content = text_.substr(begin, end - begin);
        if (begin == start && (content.starts_with("---") || content.starts_with("...") || content[0] == '%'))
          throw OutsideSubset{};
        lines_.push_back({start, begin, end, number});
      }
      start = stop + 1;
      ++number;
    }
  }

  [[nodiscard]] YAML::Mark markAt(std::size_t offset) const {
    // The line holding `offset`: the current one, or (for document start) the first.
    const ContentLine& line = line_ < lines_.size() && offset >= lines_[line_].start ? lines_[line_] : lines_[0];
    YAML::Mark mark;
    mark.pos = static_cast<int>(offset);
    mark.line = line.number;
    mark.column = static_cast<int>(offset - line.start);
    return mark;
  }

  [[nodiscard]] const ContentLine& current() const { return lines_[line_]; }

  void enter() {
    if (++depth_ > kMaxDepth) throw OutsideSubset{};
  }

  // A block node whose first line is the current one, indented more than `parent_indent`.
  void blockNode(int parent_indent) {
    if (line_ >= lines_.size()) throw OutsideSubset{};
    const ContentLine& line = current();
    if (line.indent() <= parent_indent) throw OutsideSubset{};  // an empty value (null)
    if (isDash(line.begin)) {
      blockSequence(line.indent());
    } else {
      blockMapping(line.indent(), line.begin);
    }
  }

  [[nodiscard]] bool isDash(std::size_t at) const {
    const ContentLine& line = current();
    return text_[at] == '-' && (at + 1 == line.end || text_[at + 1] == ' ');
  }

  [[nodiscard]] std::size_t skipSpaces(std::size_t at) const {
    while (at < current().end && text_[at] == ' ') ++at;
    return at;
  }

  void blockSequence(int column) {
    enter();
    handler_.OnSequenceStart(markAt(current().begin), "?", YAML::anchor_t{0}, YAML::EmitterStyle::Block);
    while (true) {
      const std::size_t item = skipSpaces(current().begin + 1);
      if (item == current().end) throw OutsideSubset{};  // the item on the next lines
      inlineNode(item, true);
      if (line_ == lines_.size()) break;
      const ContentLine& next = current();
      if (next.indent() > column) throw OutsideSubset{};
      if (next.indent() < column || !isDash(next.begin)) break;
    }
    handler_.OnSequenceEnd();
    --depth_;
  }

  // A block mapping whose keys sit at `column`; the first key starts at `first_key` on the
  // current line (after "- " when the mapping is a sequence item).
  void blockMapping(int column, std::size_t first_key) {
    enter();
    handler_.OnMapStart(markAt(first_key), "?", YAML::anchor_t{0}, YAML::EmitterStyle::Block);
    std::size_t key = first_key;
    while (true) {
      const std::size_t colon = plainBlockEnd(key);
      if (colon == current().end || text_[colon] != ':') throw OutsideSubset{};  // not a key
      emitPlain(key, colon);
      const std::size_t value = skipSpaces(colon + 1);
      if (value == current().end) {
        ++line_;
        blockNode(column);
      } else {
        inlineNode(value, false);
      }
      if (line_ == lines_.size()) break;
      const ContentLine& next = current();
      if (next.indent() > column) throw OutsideSubset{};  // a continuation line
      if (next.indent() < column) break;
      if (isDash(next.begin)) throw OutsideSubset{};
      key = next.begin;
    }
    handler_.OnMapEnd();
    --depth_;
  }

  // The node starting at `at` on the current line and ending with it; a compact mapping
  // ("- key: value") only where `mapping_allowed`. Moves to the next line.
  void inlineNode(std::size_t at, bool mapping_allowed) {
    const ContentLine& line = current();
    const char c = text_[at];
    if (c == '{' || c == '[') {
      const std::size_t end = flowNode(at);
      if (skipSpaces(end) != line.end) throw OutsideSubset{};
      ++line_;
      return;
    }
    if (c == '"' || c == '\'') {
      const std::size_t end = quoted(at);
      if (end != line.end) throw OutsideSubset{};  // a quoted key, or text after the quote
      ++line_;
      return;
    }
    if (isDash(at)) throw OutsideSubset{};  // a nested compact sequence
    const std::size_t stop = plainBlockEnd(at);
    if (stop != line.end) {  // "key: ..." : a compact mapping
      if (!mapping_allowed) throw OutsideSubset{};
      blockMapping(static_cast<int>(at - line.start), at);
      return;
    }
    emitPlain(at, stop);
    ++line_;
  }

  void startOfPlain(std::size_t at) const {
    const char c = text_[at];
    if (!isIndicator(c)) return;
    // "-1.5", "-x": a '-' followed by a safe character starts a plain scalar.
    if (c == '-' && at + 1 < current().end && !isIndicator(text_[at + 1]) && text_[at + 1] != ' ') return;
    throw OutsideSubset{};
  }

  // End of the plain block scalar at `at`: the ':' of "key:" / "key: ", or the line's end.
  [[nodiscard]] std::size_t plainBlockEnd(std::size_t at) const {
    startOfPlain(at);
    const std::size_t end = current().end;
    for (std::size_t i = at; i < end; ++i) {
      const char c = text_[i];
      if (c == ':' && (i + 1 == end || text_[i + 1] == ' ')) return i;
      if (c == '#' && text_[i - 1] == ' ') throw OutsideSubset{};  // a trailing comment
      if (isFlowIndicator(c)) throw OutsideSubset{};
    }
    return end;
  }

  // A one-line flow mapping or list at `at`; returns the offset after its closing bracket.
  std::size_t flowNode(std::size_t at) {
    enter();
    const bool mapping = text_[at] == '{';
    const char close = mapping ? '}' : ']';
    if (mapping)
      handler_.OnMapStart(markAt(at), "?", YAML::anchor_t{0}, YAML::EmitterStyle::Flow);
    else
      handler_.OnSequenceStart(markAt(at), "?", YAML::anchor_t{0}, YAML::EmitterStyle::Flow);
    std::size_t i = skipSpaces(at + 1);
    if (i < current().end && text_[i] == close) {
      ++i;
    } else {
      while (true) {
        if (mapping) {
          const std::size_t key_end = plainFlowEnd(i);
          if (key_end >= current().end || text_[key_end] != ':') throw OutsideSubset{};
          emitPlain(i, key_end);
          i = skipSpaces(key_end + 1);
        }
        i = skipSpaces(flowValue(i));
        if (i >= current().end) throw OutsideSubset{};  // continues on the next line
        if (text_[i] == close) {
          ++i;
          break;
        }
        if (text_[i] != ',') throw OutsideSubset{};
        i = skipSpaces(i + 1);
        if (i >= current().end || text_[i] == close) throw OutsideSubset{};  // a trailing comma
      }
    }
    if (mapping)
      handler_.OnMapEnd();
    else
      handler_.OnSequenceEnd();
    --depth_;
    return i;
  }

  // A value inside a flow collection; returns the offset after it.
  std::size_t flowValue(std::size_t at) {
    if (at >= current().end) throw OutsideSubset{};
    const char c = text_[at];
    if (c == '{' || c == '[') return flowNode(at);
    if (c == '"' || c == '\'') return quoted(at);
    const std::size_t end = plainFlowEnd(at);
    if (end < current().end && text_[end] == ':') throw OutsideSubset{};  // a pair inside a list
    emitPlain(at, end);
    return end;
  }

  // End of the plain flow scalar at `at`: a flow indicator, or the ':' of "key: ".
  [[nodiscard]] std::size_t plainFlowEnd(std::size_t at) const {
    if (at >= current().end) throw OutsideSubset{};
    startOfPlain(at);
    const std::size_t end = current().end;
    for (std::size_t i = at; i < end; ++i) {
      const char c = text_[i];
      if (isFlowIndicator(c)) return i;
      if (c == ':') {
        if (i + 1 < end && text_[i + 1] == ' ') return i;
        throw OutsideSubset{};
      }
      // yaml-cpp ends or refuses flow scalars at some characters YAML allows inside them ("1?2"
      // is "unknown token"): only ids, numbers and words are read here.
      if (!isFlowScalarChar(c)) throw OutsideSubset{};
    }
    throw OutsideSubset{};  // the flow collection continues on the next line
  }

  // A quoted scalar without escapes on one line; returns the offset after the closing quote.
  std::size_t quoted(std::size_t at) {
    const char quote = text_[at];
    const std::size_t end = current().end;
    for (std::size_t i = at + 1; i < end; ++i) {
      const char c = text_[i];
      if (c == '\\' && quote == '"') throw OutsideSubset{};
      if (c != quote) continue;
      if (quote == '\'' && i + 1 < end && text_[i + 1] == '\'') throw OutsideSubset{};  // '' escape
      std::size_t after = i + 1;
      // A quoted key ("a": 1) is left to yaml-cpp.
      const std::size_t next = skipSpaces(after);
      if (next < end && text_[next] == ':') throw OutsideSubset{};
      handler_.OnScalar(markAt(at), "!", YAML::anchor_t{0}, std::string(text_.substr(at + 1, i - at - 1)));
      return after;
    }
    throw OutsideSubset{};  // unterminated on this line
  }

  // The plain scalar [at, stop), trailing spaces dropped.
  void emitPlain(std::size_t at, std::size_t stop) {
    while (stop > at && text_[stop - 1] == ' ') --stop;
    const std::string_view value = text_.substr(at, stop - at);
    if (isNullText(value)) throw OutsideSubset{};  // yaml-cpp's null events are left to it
    handler_.OnScalar(markAt(at), "?", YAML::anchor_t{0}, std::string(value));
  }

  std::string_view text_;
  YAML::EventHandler& handler_;
  std::vector<ContentLine> lines_;
  std::size_t line_ = 0;
  int depth_ = 0;
};

}  // namespace

bool readPlainYaml(std::string_view text, YAML::EventHandler& handler) {
  try {
    PlainReader(text, handler).read();
    return true;
  } catch (const OutsideSubset&) {
    return false;
  }
}

}  // namespace cedplan::io::detail
