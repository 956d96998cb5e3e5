#pragma once
// How the pool writes numbers for people: fixed decimals with "-" for a
// missing value, and p-values in the 3-decimal / exponent style of papers.
#include <cmath>
#include <cstdio>
#include <string>

namespace jam::pool {

inline std::string fixed_or_dash(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// "0.012", "3.0e-05"; "-" for a missing p.
inline std::string p_number(double p) {
  if (!std::isfinite(p)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, p < 0.001 ? "%.1e" : "%.3f", p);
  return b;
}

}  // namespace jam::pool
