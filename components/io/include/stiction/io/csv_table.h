#pragma once

#include <string>
#include <vector>

namespace stiction::io {

/// A numeric CSV file read whole: a header row of column names, then rows of
/// numbers. An empty cell reads as NaN.
struct CsvTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  /// Index of `name`; throws ConfigError "PATH: missing column 'NAME'".
  std::size_t Column(const std::string& name) const;
};

/// Reads `path`. Throws ConfigError naming the file, the line and the column
/// when the file cannot be read, a row has the wrong number of cells, or a
/// cell is not a number.
CsvTable ReadCsvTable(const std::string& path);

}  // namespace stiction::io
