#include "io/matpower_parser.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <span>
#include <system_error>

#include "cedplan/io/diagnostic.hpp"
#include "io/matpower_lexer.hpp"

namespace cedplan::io::detail {

namespace {

using Kind = MatlabToken::Kind;
using Statement = std::span<const MatlabToken>;

bool isPunct(const MatlabToken& t, std::string_view p) { return t.kind == Kind::Punct && t.text == p; }
bool isIdentifier(const MatlabToken& t, std::string_view name) { return t.kind == Kind::Identifier && t.text == name; }

// Tokens joined by single spaces; commas inside [ ] dropped (there they separate like blanks).
std::string normalized(Statement tokens) {
  std::string out;
  int brackets = 0;
  for (const MatlabToken& t : tokens) {
    if (isPunct(t, "[")) ++brackets;
    if (isPunct(t, "]")) --brackets;
    if (brackets > 0 && isPunct(t, ",")) continue;
    if (!out.empty()) out += ' ';
    out += t.text;
  }
  return out;
}

class Parser {
 public:
  Parser(std::span<const MatlabToken> tokens, const std::string& file) : tokens_(tokens), file_(file) {}

  MatpowerFileContent run() {
    std::size_t start = 0;
    std::vector<const MatlabToken*> open;  // brackets not yet closed
    for (std::size_t i = 0; i < tokens_.size(); ++i) {
      const MatlabToken& t = tokens_[i];
      if (t.kind == Kind::Punct && (t.text == "[" || t.text == "(" || t.text == "{")) {
        open.push_back(&t);
      } else if (t.kind == Kind::Punct && (t.text == "]" || t.text == ")" || t.text == "}")) {
        const char expected = t.text == "]" ? '[' : t.text == ")" ? '(' : '{';
        if (open.empty() || open.back()->text[0] != expected) {
          fail(t, "unbalanced '" + std::string(t.text) + "'",
               open.empty() ? "no bracket is open here" : "a closing bracket for '" + std::string(open.back()->text) +
                                                              "' of line " + std::to_string(open.back()->line));
        }
        open.pop_back();
      } else if (open.empty() && (t.kind == Kind::Newline || isPunct(t, ";") || isPunct(t, ","))) {
        statement(tokens_.subspan(start, i - start));
        start = i + 1;
      }
    }
    if (!open.empty()) {
      fail(*open.back(), "'" + std::string(open.back()->text) + "' is never closed", "a matching closing bracket");
    }
    statement(tokens_.subspan(start));
    return std::move(content_);
  }

 private:
  [[noreturn]] void fail(const MatlabToken& at, std::string what, std::string expected, std::string key = "") const {
    throw InputError({Diagnostic{file_, at.line, at.column, std::move(what), std::move(key), std::move(expected)}});
  }

  void statement(Statement s) {
    if (s.empty()) return;
    if (isIdentifier(s[0], "function")) {
      functionLine(s);
    } else if (s.size() >= 4 && isIdentifier(s[0], output_) && isPunct(s[1], ".") && s[2].kind == Kind::Identifier) {
      if (isPunct(s[3], "=") && !(s.size() > 4 && isPunct(s[4], "="))) {
        fieldAssignment(std::string(s[2].text), s);
      } else if (isPunct(s[3], "(")) {
        indexedAssignment(std::string(s[2].text), s);
      }
    } else if (s.size() >= 2 && s[0].kind == Kind::Identifier && isPunct(s[1], "=") &&
               !(s.size() > 2 && isPunct(s[2], "="))) {
      variables_[std::string(s[0].text)] = normalized(s.subspan(2));
    }
  }

  // function mpc = case5   (or: function case5)
  void functionLine(Statement s) {
    if (s.size() >= 4 && isPunct(s[2], "=") && s[1].kind == Kind::Identifier && s[3].kind == Kind::Identifier) {
      output_ = std::string(s[1].text);
      content_.function_name = std::string(s[3].text);
    } else if (s.size() >= 2 && s[1].kind == Kind::Identifier) {
      content_.function_name = std::string(s[1].text);
    }
  }

  void fieldAssignment(const std::string& field, Statement s) {
    const Statement rhs = s.subspan(4);
    const std::string key = output_ + "." + field;
    if (field == "bus" || field == "gen" || field == "branch") {
      MatlabMatrix& matrix = field == "bus" ? content_.bus : field == "gen" ? content_.gen : content_.branch;
      if (matrix.present) fail(s[0], key + " is assigned twice", "one assignment of each matrix", key);
      if (rhs.empty() || !isPunct(rhs.front(), "[") || !isPunct(rhs.back(), "]")) {
        fail(rhs.empty() ? s[3] : rhs.front(), key + " is not a matrix literal", "'" + key + " = [ ... ];'", key);
      }
      matrix = parseMatrix(rhs.subspan(1, rhs.size() - 2), key);
      matrix.line = s[0].line;
      matrix.column = s[0].column;
    } else if (field == "baseMVA") {
      const std::optional<double> value = scalar(rhs);
      if (!value) fail(rhs.empty() ? s[3] : rhs.front(), key + " is not a number", "'" + key + " = 100;'", key);
      content_.base_mva = value;
      content_.base_line = s[0].line;
      content_.base_column = s[0].column;
    } else if (field == "version" && rhs.size() == 1 && rhs[0].kind == Kind::String) {
      content_.version = std::string(rhs[0].text.substr(1, rhs[0].text.size() - 2));
    }
  }

  // A number, optionally signed, or Inf/NaN.
  static std::optional<double> scalar(Statement rhs) {
    double sign = 1.0;
    if (rhs.size() == 2 && (isPunct(rhs[0], "-") || isPunct(rhs[0], "+"))) {
      sign = rhs[0].text == "-" ? -1.0 : 1.0;
      rhs = rhs.subspan(1);
    }
    if (rhs.size() != 1) return std::nullopt;
    if (rhs[0].kind == Kind::Number) return sign * rhs[0].number;
    return std::nullopt;
  }

  MatlabMatrix parseMatrix(Statement body, const std::string& key) const {
    MatlabMatrix matrix;
    matrix.present = true;
    std::vector<MatrixCell> row;
    const auto endRow = [&] {
      if (row.empty()) return;
      if (!matrix.rows.empty() && row.size() != matrix.rows.front().size()) {
        MatlabToken at;
        at.line = row.front().line;
        at.column = row.front().column;
        fail(at, "row " + std::to_string(matrix.rows.size() + 1) + " of " + key + " has " + std::to_string(row.size()) +
                     " columns",
             "every row with the " + std::to_string(matrix.rows.front().size()) + " columns of row 1", key);
      }
      matrix.rows.push_back(std::move(row));
      row.clear();
    };
    for (std::size_t i = 0; i < body.size(); ++i) {
      const MatlabToken& t = body[i];
      if (t.kind == Kind::Newline || isPunct(t, ";")) {
        endRow();
      } else if (isPunct(t, ",")) {
        continue;
      } else {
        double sign = 1.0;
        const MatlabToken& first = t;
        const MatlabToken* value = &t;
        if ((isPunct(t, "-") || isPunct(t, "+")) && i + 1 < body.size()) {
          const MatlabToken& next = body[i + 1];
          if (next.line != t.line || next.column != t.column + 1) {
            fail(t, "'" + std::string(t.text) + "' separated from its number in " + key,
                 "plain numbers (a sign must touch its number; expressions are not supported)", key);
          }
          sign = t.text == "-" ? -1.0 : 1.0;
          value = &next;
          ++i;
        }
        MatrixCell cell{0.0, first.line, first.column};
        if (value->kind == Kind::Number) {
          cell.value = sign * value->number;
        } else if (value->kind == Kind::Identifier && (value->text == "Inf" || value->text == "inf")) {
          cell.value = sign * std::numeric_limits<double>::infinity();
        } else if (value->kind == Kind::Identifier && (value->text == "NaN" || value->text == "nan")) {
          cell.value = std::numeric_limits<double>::quiet_NaN();
        } else {
          fail(*value, "unexpected '" + std::string(value->text) + "' in " + key,
               "numbers separated by blanks or ',', rows by ';' or line ends", key);
        }
        row.push_back(cell);
      }
    }
    endRow();
    return matrix;
  }

  [[nodiscard]] bool variableIs(const std::string& name, const std::string& text) const {
    const auto it = variables_.find(name);
    return it != variables_.end() && it->second == text;
  }

  [[nodiscard]] std::optional<double> numericVariable(const std::string& name) const {
    const auto it = variables_.find(name);
    if (it == variables_.end()) return std::nullopt;
    const std::string& text = it->second;
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    return value;
  }

  // mpc.bus(:, ...) = ... : only the conversions of MATPOWER's own ohm/kW case files.
  void indexedAssignment(const std::string& field, Statement s) {
    if (field != "bus" && field != "gen" && field != "branch" && field != "baseMVA") return;
    const std::string text = normalized(s);
    const std::string m = output_ + " . ";
    const std::string ohms = m + "branch ( : , [ BR_R BR_X ] ) = " + m + "branch ( : , [ BR_R BR_X ] ) / ( Vbase ^ 2 / Sbase )";
    const std::string kilo = m + "bus ( : , [ PD QD ] ) = " + m + "bus ( : , [ PD QD ] ) / 1e3";
    const std::string reactive = m + "bus ( : , QD ) = " + m + "bus ( : , PD ) * sin ( acos ( pf ) )";
    const std::string active = m + "bus ( : , PD ) = " + m + "bus ( : , PD ) * pf";
    CaseConversion conversion{CaseConversion::Kind::LoadsKiloToMega, 1.0, s[0].line, text};
    if (text == ohms && variableIs("Vbase", m + "bus ( 1 , BASE_KV ) * 1e3") && variableIs("Sbase", m + "baseMVA * 1e6")) {
      conversion.kind = CaseConversion::Kind::BranchOhmsToPerUnit;
    } else if (text == kilo) {
      conversion.kind = CaseConversion::Kind::LoadsKiloToMega;
    } else if (text == reactive && numericVariable("pf")) {
      conversion.kind = CaseConversion::Kind::ReactiveLoadsOnly;
    } else if (text == active && numericVariable("pf")) {
      conversion.kind = CaseConversion::Kind::LoadsTimesFactor;
      conversion.factor = *numericVariable("pf");
    } else {
      fail(s[0], "unsupported change of " + output_ + "." + field + " after its definition: '" + text + "'",
           "only the unit conversions of MATPOWER's ohm/kW case files (docs/import.md); convert the case to plain "
           "matrices first",
           output_ + "." + field);
    }
    content_.conversions.push_back(std::move(conversion));
  }

  std::span<const MatlabToken> tokens_;
  const std::string& file_;
  std::string output_ = "mpc";
  std::map<std::string, std::string> variables_;  // scalar variables: normalized right-hand side
  MatpowerFileContent content_;
};

}  // namespace

MatpowerFileContent parseMatpowerFile(std::string_view text, const std::string& file) {
  const std::vector<MatlabToken> tokens = tokenizeMatlab(text, file);
  return Parser(tokens, file).run();
}

}  // namespace cedplan::io::detail
