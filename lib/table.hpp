// The tables the analysis tools write (fabric, gofr, percolate, freevol), and the one rule
// that picks an output format from --format and the output path.
//
// A table is CSV: '#' comment lines (the command line, the scalars), a header, then rows
// whose numbers are in the shortest text that reads back to the same double (num()) and
// whose integers are plain integers. The JSON form of a tool's output is the tool's own
// document; write_table() writes whichever of the two --format chose, atomically.
#pragma once
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sj {

// Every kind of file a tool writes: particle files (H5MD, extended XYZ, LAMMPS data, GSD) and tables.
enum class OutputFormat { h5md, xyz, lammps_data, gsd, csv, json_doc };  // json_doc: a JSON document

// The one format rule. `requested` is a format name (h5md or h5, xyz or extxyz, lammps-data,
// gsd, csv, json) or "auto"; auto goes by the extension of `path` (.h5 .h5md, .xyz .extxyz,
// .data .lmp, .gsd, .csv, .json)
// when that format is one of `allowed`, else `fallback`. A name not in `allowed` is a
// UsageError naming --format and the allowed names.
OutputFormat choose_output_format(const std::string& requested, const std::string& path,
                                  std::initializer_list<OutputFormat> allowed, OutputFormat fallback);
const char* format_name(OutputFormat f);
inline bool is_particle_format(OutputFormat f) {
  return f == OutputFormat::h5md || f == OutputFormat::xyz || f == OutputFormat::lammps_data || f == OutputFormat::gsd;
}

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
void write_table(const std::string& path, OutputFormat format, const Table& table, const nlohmann::json& document);
// The text write_table() would write.
std::string table_text(OutputFormat format, const Table& table, const nlohmann::json& document);

}  // namespace sj
