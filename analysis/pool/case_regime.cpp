#include "analysis/pool/case_regime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace jam::pool {

namespace {
std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100.0 * v);
  return b;
}
}  // namespace

CaseRegime case_regime(const PoolCase& c, const RegimeParams& p) {
  CaseRegime r;
  r.name = c.name;
  r.base = c.base;
  r.gap_over_d90 = (c.gap && c.d90 && *c.d90 > 0.0) ? *c.gap / *c.d90 : std::numeric_limits<double>::quiet_NaN();
  r.coverage = 1.0 - c.empty_fraction;
  const double length = c.x_max - c.x_min;
  const double front_end = c.x_min + p.front_length;
  double total = 0.0, front = 0.0;
  for (std::size_t b = 0; b < c.bin_volume.size(); ++b) {
    const double w = c.bin_hi[b] - c.bin_lo[b];
    if (!(w > 0.0) || !std::isfinite(c.bin_volume[b])) continue;
    const double v = c.bin_volume[b] * w;
    total += v;
    front += v * std::clamp((front_end - c.bin_lo[b]) / w, 0.0, 1.0);
  }
  // Nothing deposited at all: no front share to speak of (and full slip below).
  r.front_share = total > 0.0 ? front / total : std::numeric_limits<double>::quiet_NaN();
  const double u = std::min(1.0, p.front_length / length);
  r.front_threshold = std::min(2.0 * u, 0.5 * (1.0 + u));
  std::size_t unplaced = 0;
  for (const PoolEvent& e : c.events) {
    // The start of the motion is not a jam at the gap: the rate is of jams at constant speed.
    if (e.before_constant_speed) continue;
    if (!e.footprint && !e.x_layer) {
      ++unplaced;
      continue;
    }
    const bool on = e.footprint ? (e.footprint->second > c.x_min && e.footprint->first < c.x_max)
                                : (e.x_layer && *e.x_layer >= c.x_min && *e.x_layer < c.x_max);
    if (!on) continue;
    ++r.jams_on_layer;
    if (e.jam_class == "long") ++r.long_jams_on_layer;
  }
  // Jams that cannot be placed (no blade path or thickness) or no signal at all: the rate is unknown, not 0.
  const bool jams_known = c.signal_available && unplaced == 0;
  r.jam_rate = jams_known ? static_cast<double>(r.jams_on_layer) / length : std::numeric_limits<double>::quiet_NaN();
  const std::string measured = "coverage " + pct(r.coverage) + ", " + pct(r.front_share) + " of the layer's volume on its first " +
                               std::to_string(static_cast<int>(std::lround(p.front_length * 1e3))) + " mm (uniform " +
                               pct(u) + "), " + std::to_string(r.jams_on_layer) + " jams on the layer";
  if (total <= 0.0) {
    r.regime = "full slip";
    r.reason = "nothing deposited on the layer";
  } else if (r.coverage < p.slip_max_coverage && r.front_share >= r.front_threshold) {
    r.regime = "full slip";
    r.reason = measured + ": coverage < " + pct(p.slip_max_coverage) + " and front share >= " + pct(r.front_threshold);
  } else if (r.coverage < p.free_min_coverage && !jams_known) {
    r.regime = "unknown";
    r.reason = measured + (c.signal_available ? ", but " + std::to_string(unplaced) +
                                                    " jams without a place on the layer (no blade path or thickness)"
                                              : ", but no force signal: the jams are unknown");
  } else if (r.coverage >= p.free_min_coverage || r.jams_on_layer == 0) {
    r.regime = "free flow";
    r.reason = measured + (r.coverage >= p.free_min_coverage ? ": coverage >= " + pct(p.free_min_coverage)
                                                             : ": not full slip and no jam on the layer");
  } else {
    r.regime = "jamming-limited";
    r.reason = measured + ": not full slip, coverage < " + pct(p.free_min_coverage) + " with jams on the layer";
  }
  return r;
}

}  // namespace jam::pool
