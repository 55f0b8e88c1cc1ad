#pragma once
// A comma-separated table with a header row (RFC 4180 quoting), each field keeping its
// line and column for diagnostics. Throws InputError on a missing file or malformed quoting.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cedplan/io/diagnostic.hpp"

namespace cedplan::io::detail {

struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
  std::vector<int> columns;  // 1-based column of each field
};

class CsvTable {
 public:
  CsvTable(std::string file, std::vector<std::string> header, std::vector<CsvRow> rows);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::vector<CsvRow>& rows() const { return rows_; }
  // Column index of `name`; records a problem (and returns nullopt) when the column is missing.
  [[nodiscard]] std::optional<std::size_t> column(const std::string& name, std::vector<Diagnostic>& problems) const;

  [[nodiscard]] std::string text(const CsvRow& row, std::size_t column) const;
  // A finite number; records a problem naming `key` otherwise.
  [[nodiscard]] std::optional<double> number(const CsvRow& row, std::size_t column, const std::string& key,
                                             std::vector<Diagnostic>& problems) const;
  [[nodiscard]] Diagnostic at(const CsvRow& row, std::size_t column, std::string what, std::string key,
                              std::string expected) const;

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::vector<CsvRow> rows_;
};

[[nodiscard]] CsvTable readCsvTable(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace cedplan::io::detail
