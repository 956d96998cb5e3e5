#include "analysis/plot/ticks.hpp"

#include <algorithm>
#include <cmath>

#include "sim/schema/number_text.hpp"

namespace jam::plot {

double nice_step(double range, int target) {
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / static_cast<double>(std::max(1, target));
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double scaled = raw / magnitude;  // in [1, 10)
  // 2.5 keeps quarter steps (0, 0.25, 0.5 ...) available: common for ranges
  // of about one unit, where 2 gives too few ticks and 5 too many.
  for (const double m : {1.0, 2.0, 2.5, 5.0}) {
    if (scaled <= m * (1.0 + 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (hi < lo) std::swap(lo, hi);
  if (!(hi > lo)) {
    const double pad = lo != 0.0 ? 0.05 * std::abs(lo) : 0.5;
    lo -= pad;
    hi += pad;
  }
  const double step = nice_step(hi - lo, target);
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  std::vector<double> ticks;
  for (double k = k0; k <= k1; k += 1.0) {
    const double v = k * step;
    ticks.push_back(v == 0.0 ? 0.0 : v);  // no "-0"
  }
  return ticks;
}

std::string format_tick(double value, double step) {
  if (value == 0.0) return "0";
  const double s = std::abs(step) > 0.0 ? std::abs(step) : std::abs(value);
  // Decimals that show the step exactly: 0.25 needs 2, 0.5 needs 1, 5 needs 0.
  int decimals = 0;
  while (decimals < 7) {
    const double scaled = s * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    ++decimals;
  }
  if (decimals > 6 || std::abs(value) >= 1e7) return schema::general(value, 3);
  return schema::fixed(value, decimals);
}

}  // namespace jam::plot
