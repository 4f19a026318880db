#include "table.hpp"

#include <algorithm>
#include <sstream>

#include "errors.hpp"
#include "particle_io.hpp"
#include "stats.hpp"

namespace sj {

namespace {
bool ends_with(const std::string& s, const char* tail) {
  const std::string t(tail);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}
}  // namespace

const char* format_name(OutputFormat f) {
  switch (f) {
    case OutputFormat::h5md:
      return "h5md";
    case OutputFormat::xyz:
      return "xyz";
    case OutputFormat::lammps_data:
      return "lammps-data";
    case OutputFormat::gsd:
      return "gsd";
    case OutputFormat::csv:
      return "csv";
    case OutputFormat::json_doc:
      return "json";
  }
  return "?";
}

OutputFormat choose_output_format(const std::string& requested, const std::string& path,
                                  std::initializer_list<OutputFormat> allowed, OutputFormat fallback) {
  const auto ok = [&](OutputFormat f) { return std::find(allowed.begin(), allowed.end(), f) != allowed.end(); };
  if (requested == "auto") {
    OutputFormat by_name = fallback;
    if (ends_with(path, ".h5") || ends_with(path, ".h5md"))
      by_name = OutputFormat::h5md;
    else if (ends_with(path, ".xyz") || ends_with(path, ".extxyz"))
      by_name = OutputFormat::xyz;
    else if (ends_with(path, ".data") || ends_with(path, ".lmp"))
      by_name = OutputFormat::lammps_data;
    else if (ends_with(path, ".gsd"))
      by_name = OutputFormat::gsd;
    else if (ends_with(path, ".json"))
      by_name = OutputFormat::json_doc;
    else if (ends_with(path, ".csv"))
      by_name = OutputFormat::csv;
    // A name that says one format while the tool writes another (gofr -o g.h5 wrote CSV into
    // it; a particle file named .csv got HDF5) is refused: --format says so when meant.
    const bool recognised = ends_with(path, ".h5") || ends_with(path, ".h5md") || ends_with(path, ".xyz") ||
                            ends_with(path, ".extxyz") || ends_with(path, ".data") || ends_with(path, ".lmp") ||
                            ends_with(path, ".gsd") || ends_with(path, ".json") || ends_with(path, ".csv");
    if (recognised && !ok(by_name)) {
      std::string names;
      for (OutputFormat f : allowed) names += std::string(names.empty() ? "" : ", ") + format_name(f);
      throw UsageError("-o " + path + " names a " + format_name(by_name) + " file, but this output is " + names +
                       ": give the file that extension, or --format to write it anyway");
    }
    return ok(by_name) ? by_name : fallback;
  }
  for (OutputFormat f : allowed) {
    const std::string name = format_name(f);
    if (requested == name || (f == OutputFormat::h5md && requested == "h5") ||
        (f == OutputFormat::xyz && requested == "extxyz") || (f == OutputFormat::lammps_data && requested == "lammps"))
      return f;
  }
  std::string names;
  for (OutputFormat f : allowed) names += std::string(format_name(f)) + ", ";
  throw UsageError("--format must be " + names + "or auto, not '" + requested + "'");
}

TableCell::TableCell(double x) : text(num(x)) {}

Table& Table::comment(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) comments_.push_back(line);
  return *this;
}

Table& Table::row(const std::vector<TableCell>& cells) {
  if (cells.size() != columns_.size())
    throw InternalError("table row has " + std::to_string(cells.size()) + " cells for " +
                        std::to_string(columns_.size()) + " columns");
  std::vector<std::string> r;
  r.reserve(cells.size());
  for (const TableCell& c : cells) r.push_back(c.text);
  rows_.push_back(std::move(r));
  return *this;
}

std::string Table::csv() const {
  std::ostringstream out;
  for (const std::string& c : comments_) out << "# " << c << "\n";
  for (size_t k = 0; k < columns_.size(); ++k) out << (k ? "," : "") << columns_[k];
  out << "\n";
  for (const auto& r : rows_) {
    for (size_t k = 0; k < r.size(); ++k) out << (k ? "," : "") << r[k];
    out << "\n";
  }
  return out.str();
}

std::string table_text(OutputFormat format, const Table& table, const nlohmann::json& document) {
  if (format == OutputFormat::json_doc) return document.dump(1) + "\n";
  if (format == OutputFormat::csv) return table.csv();
  throw InternalError(std::string("a table cannot be written as ") + format_name(format));
}

void write_table(const std::string& path, OutputFormat format, const Table& table, const nlohmann::json& document) {
  const std::string text = table_text(format, table, document);
  write_output(path, text.data(), text.size(), "");
}

}  // namespace sj
