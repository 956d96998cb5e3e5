#include "analysis/signal/constant_speed.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "analysis/signal/baseline.hpp"

namespace jam::signal {

std::optional<CruiseStart> cruise_start(std::span<const double> time, std::span<const double> x, double tolerance,
                                        std::size_t hold) {
  if (time.size() != x.size()) throw std::invalid_argument("cruise_start: time and x differ in length");
  if (!(tolerance > 0.0 && tolerance < 1.0)) throw std::invalid_argument("cruise_start: expected 0 < tolerance < 1");
  if (hold == 0) throw std::invalid_argument("cruise_start: expected hold >= 1");
  if (time.size() < hold + 1) return std::nullopt;
  std::vector<double> v(time.size() - 1);
  for (std::size_t i = 0; i + 1 < time.size(); ++i) {
    const double dt = time[i + 1] - time[i];
    if (!(dt > 0.0)) throw std::invalid_argument("cruise_start: expected increasing times");
    v[i] = (x[i + 1] - x[i]) / dt;
  }
  double top = 0.0;
  for (const double s : v)
    if (std::isfinite(s)) top = std::max(top, s);
  if (!(top > 0.0)) return std::nullopt;
  std::vector<double> cruising;
  for (const double s : v)
    if (std::isfinite(s) && s >= 0.5 * top) cruising.push_back(s);
  const double u = median(cruising);
  const auto within = [&](double s) { return std::isfinite(s) && std::abs(s - u) <= tolerance * u; };
  for (std::size_t i = 0; i + hold <= v.size(); ++i) {
    bool all = true;
    for (std::size_t k = i; k < i + hold && all; ++k) all = within(v[k]);
    if (all) return CruiseStart{time[i], u};
  }
  return std::nullopt;  // never steady for `hold` intervals: a ramp to the end
}

}  // namespace jam::signal
