#include "run_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "emma/sdk/errors.hpp"

namespace emma::cli {
namespace {

// trajectory.csv's text columns (the loop's mode and the fault in force): kept as NaN, not parsed.
bool is_text_column(const std::string& name) {
  return name == "loop" || name == "fault";
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw ConfigError({file, 1, 0}, name, "missing column");
  return static_cast<int>(it - columns.begin());
}

CsvTable read_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError({file, 0, 0}, "", "cannot read the file");
  CsvTable t;
  t.file = file;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw ConfigError({file, 1, 0}, "", "no header line");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) t.columns.push_back(name);
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::vector<double>& row = t.rows.emplace_back();
    row.reserve(t.columns.size());
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      const int column = static_cast<int>(row.size());
      if (column < static_cast<int>(t.columns.size()) && is_text_column(t.columns[column])) {
        row.push_back(std::nan(""));
        continue;
      }
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(v))
        throw ConfigError({file, line_number, column + 1},
                          column < static_cast<int>(t.columns.size()) ? t.columns[column] : "",
                          "not a finite number: '" + cell + "'");
      row.push_back(v);
    }
    // An empty last cell (no fault in force) leaves no field after the last comma.
    if (line.back() == ',' && row.size() + 1 == t.columns.size() && is_text_column(t.columns.back()))
      row.push_back(std::nan(""));
    if (row.size() != t.columns.size())
      throw ConfigError(
          {file, line_number, 0}, "",
          "expected " + std::to_string(t.columns.size()) + " columns, found " + std::to_string(row.size()));
  }
  return t;
}

}  // namespace emma::cli
