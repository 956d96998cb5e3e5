#include "analysis/formats/numeric_csv.hpp"

#include <charconv>
#include <fstream>
#include <limits>

#include "sim/schema/errors.hpp"

namespace jam::formats {

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells{{}};
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  for (std::string& s : cells) {
    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }
  return cells;
}

bool NumericTable::has(const std::string& name) const {
  for (const std::string& n : names)
    if (n == name) return true;
  return false;
}

const std::vector<double>& NumericTable::column(const std::string& name, const std::filesystem::path& file) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return columns[k];
  throw IoError(file.string() + ": expected a column '" + name + "'");
}

NumericTable read_numeric_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path.string() + ": cannot read");
  NumericTable t;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw IoError(path.string() + ": empty, expected a header line");
  t.names = csv_cells(line);
  t.columns.resize(t.names.size());
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = csv_cells(line);
    if (cells.size() != t.names.size())
      throw IoError(path.string() + ": line " + std::to_string(number) + ": expected " + std::to_string(t.names.size()) +
                    " cells, got " + std::to_string(cells.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double v = std::numeric_limits<double>::quiet_NaN();
      const std::string& c = cells[k];
      if (!c.empty()) {
        const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
        if (ec != std::errc{} || end != c.data() + c.size())
          throw IoError(path.string() + ": line " + std::to_string(number) + ", column '" + t.names[k] +
                        "': expected a number, got '" + c + "'");
      }
      t.columns[k].push_back(v);
    }
  }
  return t;
}

}  // namespace jam::formats
