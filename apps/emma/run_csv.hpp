// Reading back the CSV files a run folder holds (trajectory.csv, path.csv, replans.csv; docs/cli.md): a
// header of column names, then rows of numbers (trajectory.csv's text columns `loop` and `fault` read as
// NaN).
#pragma once

#include <string>
#include <vector>

namespace emma::cli {

struct CsvTable {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // each of columns.size() numbers
  // Index of `name`; throws ConfigError naming the file and the column when it is missing.
  int column(const std::string& name) const;
};

// Throws ConfigError naming the file, line and column of a cell that is not a finite number, of a row
// whose width differs from the header's, or the file when it cannot be read or has no header.
CsvTable read_csv(const std::string& file);

}  // namespace emma::cli
