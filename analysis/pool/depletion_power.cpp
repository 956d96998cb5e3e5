#include "analysis/pool/depletion_power.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>

#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::pool {

using namespace stats;

std::string depletion_power_method(const DepletionPowerParams& p) {
  return "planted across the study's own size classes: the chain ratios reordered so that their ranks follow a "
         "Gaussian copula of correlation -rho with the layer ratios' normal scores (values and ties kept); each "
         "planting through the same test (Spearman rho against " + std::to_string(p.permutations) +
         " permutations of the chain ratios over the classes, the same null for every planting; one-sided, p < " +
         schema::p_number(p.alpha) + "); power = share of " + std::to_string(p.resamples) +
         " plantings that pass; smallest detectable: where the power reaches " + schema::p_number(p.target) +
         " (linear between grid points), given as the realised rho";
}

std::optional<StabilityPowerCurve> depletion_power(const LargeParticles& l, const DepletionPowerParams& p) {
  std::vector<double> layer, chain;
  for (const ClassRow& r : l.rows)
    if (std::isfinite(r.layer_ratio) && std::isfinite(r.chain_ratio)) {
      layer.push_back(r.layer_ratio);
      chain.push_back(r.chain_ratio);
    }
  if (layer.size() < 3) return std::nullopt;
  StabilityPowerCurve c;
  c.test = "depletion";
  c.effect_unit = "planted copula correlation (negative) of chain ratio with layer ratio across size classes";
  c.effects = p.rhos;
  c.events = layer.size();
  c.cases = 1;
  const std::vector<double> score = normal_scores(layer);
  std::vector<double> sorted = chain;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());  // the largest chain ratio where w is lowest

  std::mt19937_64 rng(p.seed);
  std::vector<double> null(p.permutations), shuffled = chain;
  for (double& v : null) {
    shuffle(shuffled, rng);
    const double r = spearman(layer, shuffled);
    v = std::isfinite(r) ? -r : 0.0;  // as large_particles scores the one-sided test of rho < 0
  }
  std::vector<double> w(layer.size()), planted(layer.size());
  std::vector<std::size_t> order(layer.size());
  for (std::size_t k = 0; k < p.rhos.size(); ++k) {
    const double rho = p.rhos[k];
    rng.seed(p.seed + 7919 * (k + 1));
    std::size_t hits = 0, realised_n = 0;
    double realised = 0.0;
    for (std::size_t draw = 0; draw < p.resamples; ++draw) {
      for (std::size_t i = 0; i < w.size(); ++i) w[i] = rho * score[i] + std::sqrt(1.0 - rho * rho) * normal_draw(rng);
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w[a] < w[b]; });
      for (std::size_t j = 0; j < order.size(); ++j) planted[order[j]] = sorted[j];
      const double r = spearman(layer, planted);
      if (!std::isfinite(r)) continue;  // every chain ratio equal: nothing to plant
      realised += r;
      ++realised_n;
      if (permutation_p(null, -r) < p.alpha) ++hits;
    }
    c.detection.push_back(static_cast<double>(hits) / static_cast<double>(p.resamples));
    c.realised.push_back(realised_n > 0 ? realised / static_cast<double>(realised_n) : std::nan(""));
  }
  set_min_detectable(c, p.target);
  return c;
}

}  // namespace jam::pool
