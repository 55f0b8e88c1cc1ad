#include "io/cigre_csv.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "io/matpower_import_support.hpp"

namespace cedplan::io::detail {

CsvTable::CsvTable(std::string file, std::vector<std::string> header, std::vector<CsvRow> rows)
    : file_(std::move(file)), header_(std::move(header)), rows_(std::move(rows)) {}

std::optional<std::size_t> CsvTable::column(const std::string& name, std::vector<Diagnostic>& problems) const {
  for (std::size_t c = 0; c < header_.size(); ++c) {
    if (header_[c] == name) return c;
  }
  problems.push_back({file_, 1, 1, "column '" + name + "' is missing", name, "a header row naming it"});
  return std::nullopt;
}

std::string CsvTable::text(const CsvRow& row, std::size_t column) const {
  return column < row.fields.size() ? row.fields[column] : std::string();
}

Diagnostic CsvTable::at(const CsvRow& row, std::size_t column, std::string what, std::string key,
                        std::string expected) const {
  const int col = column < row.columns.size() ? row.columns[column] : 1;
  return {file_, row.line, col, std::move(what), std::move(key), std::move(expected)};
}

std::optional<double> CsvTable::number(const CsvRow& row, std::size_t column, const std::string& key,
                                       std::vector<Diagnostic>& problems) const {
  const std::string field = text(row, column);
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (field.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
    problems.push_back(at(row, column, "'" + field + "' is not a number", key, "a finite decimal number"));
    return std::nullopt;
  }
  return value;
}

CsvTable readCsvTable(const std::filesystem::path& path, std::size_t max_bytes) {
  const std::string file = path.string();
  const std::string text = readSourceFile(path, max_bytes);
  std::vector<CsvRow> rows;
  CsvRow row{1, {}, {}};
  std::string field;
  int line = 1;
  int column = 1;
  int field_column = 1;
  bool quoted = false;
  bool row_has_content = false;
  const auto endField = [&] {
    row.fields.push_back(std::move(field));
    row.columns.push_back(field_column);
    field.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
        column += 2;
        continue;
      }
      if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
      if (c == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
      continue;
    }
    if (c == '"' && field.empty()) {
      quoted = true;
      row_has_content = true;
    } else if (c == ',') {
      endField();
      field_column = column + 1;
      row_has_content = true;
    } else if (c == '\n') {
      if (row_has_content || !field.empty()) {
        endField();
        rows.push_back(std::move(row));
      }
      row = CsvRow{line + 1, {}, {}};
      row_has_content = false;
      ++line;
      column = 0;
      field_column = 1;
    } else if (c != '\r') {
      field += c;
      row_has_content = true;
    }
    ++column;
  }
  if (quoted) throw InputError({Diagnostic{file, line, column, "unterminated quoted field", "", "a closing '\"'"}});
  if (row_has_content || !field.empty()) {
    endField();
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError({Diagnostic{file, 0, 0, "empty table", "", "a header row and data rows"}});
  std::vector<std::string> header = std::move(rows.front().fields);
  rows.erase(rows.begin());
  return CsvTable(file, std::move(header), std::move(rows));
}

}  // namespace cedplan::io::detail
