#include "analysis/pool/layer_vs_gap.hpp"

#include <boost/math/special_functions/gamma.hpp>

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace jam::pool {

namespace {

OverCases over_cases(const std::vector<double>& v) {
  OverCases o;
  o.n = v.size();
  if (v.empty()) return o;
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  o.mean = m;
  if (v.size() < 2) return o;
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  o.sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return o;
}

struct Values {
  std::vector<double> empty, packing_mean, packing_cv, sa, laguerre_mean, patch_mean_length, patch_probability_d50;
};

void add(std::vector<double>& to, const std::optional<double>& v) {
  if (v && std::isfinite(*v)) to.push_back(*v);
}

}  // namespace

std::vector<GapRow> layer_vs_gap(const std::vector<const PoolCase*>& cases, const std::vector<CaseRegime>& regimes,
                                 double level) {
  if (!(level > 0.0 && level < 1.0)) throw std::invalid_argument("layer_vs_gap: expected 0 < level < 1");
  if (cases.size() != regimes.size()) throw std::invalid_argument("layer_vs_gap: one regime per case expected");
  // Gaps are one row when they round to the same 1e-6 of D90 (a study's 1.5 D90 read back
  // from metres lands within 1e-9 of it).
  std::map<std::pair<std::string, long long>, std::pair<GapRow, Values>> rows;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CaseRegime& g = regimes[i];
    if (!std::isfinite(g.gap_over_d90)) continue;
    auto& [row, values] = rows[{cases[i]->base, std::llround(g.gap_over_d90 * 1e6)}];
    row.base = cases[i]->base;
    row.gap_over_d90 = g.gap_over_d90;
    ++row.cases;
    if (std::isfinite(g.jam_rate)) {
      ++row.counted_cases;
      row.jams += g.jams_on_layer;
      row.length += cases[i]->x_max - cases[i]->x_min;
    }
    const LayerQuality& q = cases[i]->quality;
    values.empty.push_back(cases[i]->empty_fraction);
    add(values.packing_mean, q.packing_mean);
    add(values.packing_cv, q.packing_cv);
    add(values.sa, q.sa);
    add(values.laguerre_mean, q.laguerre_mean);
    add(values.patch_mean_length, q.patch_mean_length);
    add(values.patch_probability_d50, q.patch_probability_d50);
  }
  std::vector<GapRow> out;
  const double a = 1.0 - level;
  for (auto& [key, rv] : rows) {
    GapRow& row = rv.first;
    const Values& v = rv.second;
    if (row.counted_cases > 0 && row.length > 0.0) {
      const double mm = row.length * 1e3;
      const auto n = static_cast<double>(row.jams);
      row.per_mm = n / mm;
      row.per_mm_lo = row.jams == 0 ? 0.0 : boost::math::gamma_p_inv(n, 0.5 * a) / mm;
      row.per_mm_hi = boost::math::gamma_p_inv(n + 1.0, 1.0 - 0.5 * a) / mm;
    }
    row.empty = over_cases(v.empty);
    row.packing_mean = over_cases(v.packing_mean);
    row.packing_cv = over_cases(v.packing_cv);
    row.sa = over_cases(v.sa);
    row.laguerre_mean = over_cases(v.laguerre_mean);
    row.patch_mean_length = over_cases(v.patch_mean_length);
    row.patch_probability_d50 = over_cases(v.patch_probability_d50);
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace jam::pool
