#pragma once
// The numeric CSV tables jamscope writes (signal.csv, layer_profile.csv, ...), read back by
// the reports: a header of column names, then rows of numbers. Empty cells read as NaN
// (a column a dump lacked, e.g. blade_front_x without a blade path).
#include <filesystem>
#include <string>
#include <vector>

namespace jam::formats {

struct NumericTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[k][row]
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // The column called `name`; throws jam::IoError naming `file` and the column when absent.
  const std::vector<double>& column(const std::string& name, const std::filesystem::path& file) const;
  bool has(const std::string& name) const;
};

// The cells of one CSV line: split at commas outside double quotes, quotes dropped,
// spaces and a trailing CR trimmed.
std::vector<std::string> csv_cells(const std::string& line);

// Throws jam::IoError naming the file and line for an unreadable file, a row with the
// wrong number of cells or a cell that is not a number.
NumericTable read_numeric_csv(const std::filesystem::path& path);

}  // namespace jam::formats
