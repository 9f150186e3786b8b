#include "stiction/io/csv_table.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "stiction/core/errors.h"
#include "stiction/io/input_file.h"

namespace stiction::io {

namespace {
std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    cells.push_back(
        line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return cells;
}
}  // namespace

std::size_t CsvTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw core::ConfigError(path + ": missing column '" + name + "'");
}

CsvTable ReadCsvTable(const std::string& path) {
  RequireRegularFileIfExists(path, "CSV");
  std::ifstream in(path);
  if (!in) throw core::ConfigError("cannot open CSV file '" + path + "': " + std::strerror(errno));
  CsvTable table;
  table.path = path;
  std::string line;
  if (!std::getline(in, line))
    throw core::ConfigError(path + ": empty file, expected a header row");
  table.columns = SplitCells(line);
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCells(line);
    if (cells.size() != table.columns.size()) {
      throw core::ConfigError(path + ":" + std::to_string(line_number) + ": " +
                              std::to_string(cells.size()) + " cells, the header has " +
                              std::to_string(table.columns.size()));
    }
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string& cell = cells[i];
      if (cell.empty()) {
        row[i] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), row[i]);
      if (result.ec != std::errc() || result.ptr != cell.data() + cell.size()) {
        throw core::ConfigError(path + ":" + std::to_string(line_number) + ": column '" +
                                table.columns[i] + "' = '" + cell + "' is not a number");
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace stiction::io
