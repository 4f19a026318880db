#include "table.hpp"

#include <algorithm>
#include <sstream>

#include "errors.hpp"
#include "file_io.hpp"
#include "stats.hpp"

namespace sj {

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

std::string table_text(Format format, const Table& table, const nlohmann::json& document) {
  if (format == Format::json_doc) return document.dump(1) + "\n";
  if (format == Format::csv) return table.csv();
  throw InternalError(std::string("a table cannot be written as ") + format_name(format));
}

void write_table(const std::string& path, Format format, const Table& table, const nlohmann::json& document) {
  const std::string text = table_text(format, table, document);
  write_output(path, text.data(), text.size(), "");
}

}  // namespace sj
