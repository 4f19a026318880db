// The tables the analysis tools write (fabric, gofr, percolate, freevol, force-balance); the
// format rule they share with the particle writers is in file_format.hpp.
//
// A table is CSV: '#' comment lines (the command line, the scalars), a header, then rows
// whose numbers are in the shortest text that reads back to the same double (num()) and
// whose integers are plain integers. The JSON form of a tool's output is the tool's own
// document; write_table() writes whichever of the two --format chose, atomically.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "file_format.hpp"

namespace sj {

// One cell of a row: a double (shortest round-trip text), an integer, or text as it is.
struct TableCell {
  std::string text;
  TableCell(double x);
  TableCell(int x) : text(std::to_string(x)) {}
  TableCell(long x) : text(std::to_string(x)) {}
  TableCell(long long x) : text(std::to_string(x)) {}
  TableCell(unsigned long x) : text(std::to_string(x)) {}
  TableCell(const char* s) : text(s) {}
  TableCell(std::string s) : text(std::move(s)) {}
};

class Table {
 public:
  explicit Table(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  // A '# ' comment line above the header (may hold newlines: each line gets its '#').
  Table& comment(const std::string& text);
  // A row; it must have one cell per column (InternalError otherwise: a bug of the tool).
  Table& row(const std::vector<TableCell>& cells);
  size_t rows() const { return rows_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  std::string csv() const;

 private:
  std::vector<std::string> columns_, comments_;
  std::vector<std::vector<std::string>> rows_;
};

// Writes `table` as CSV or `document` as JSON (indent 1), by `format`, atomically to `path`
// ('-': stdout).
void write_table(const std::string& path, Format format, const Table& table, const nlohmann::json& document);
// The text write_table() would write.
std::string table_text(Format format, const Table& table, const nlohmann::json& document);

}  // namespace sj
