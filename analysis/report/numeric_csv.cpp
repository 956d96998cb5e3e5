#include "analysis/report/numeric_csv.hpp"

#include <charconv>
#include <fstream>
#include <limits>

#include "sim/schema/errors.hpp"

namespace jam::report {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells{{}};
  for (char c : line) {
    if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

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
  t.names = split(line);
  t.columns.resize(t.names.size());
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line);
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

}  // namespace jam::report
