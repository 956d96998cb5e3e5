#pragma once
// How jamscope writes a number as text: the one place for files, messages and reports, so
// the same value reads the same in a CSV, an error and a page.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace jam::schema {

// A missing number: written "-" for people (fixed_or_dash), null in JSON.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Shortest text that reads back to the same double ("0.002", "1e-05", "nan"): what the
// machine-read files (JSON, CSV, case records) hold.
inline std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// printf's %.*f: a figure with a set number of decimals for people ("42.3").
inline std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// printf's %.*g: a value with `digits` significant digits, as an error message quotes it
// (6 is what a C++ stream writes by default).
inline std::string general(double v, int digits = 6) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// fixed(), or "-" for a missing (non-finite) value in a table.
inline std::string fixed_or_dash(double v, int decimals) {
  return std::isfinite(v) ? fixed(v, decimals) : "-";
}

// general(), or "-" for a missing (non-finite) value in a table.
inline std::string general_or_dash(double v, int digits) {
  return std::isfinite(v) ? general(v, digits) : "-";
}

// A p-value in the style of papers: "0.012", "3.0e-05"; "-" when missing.
inline std::string p_number(double p) {
  if (!std::isfinite(p)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, p < 0.001 ? "%.1e" : "%.3f", p);
  return buf;
}

}  // namespace jam::schema
