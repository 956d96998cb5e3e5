#include "analysis/pool/large_particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "analysis/pool/pooled_correlation.hpp"
#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::pool {

using namespace stats;

namespace {
using schema::kNaN;
constexpr double class_tolerance = 0.01;  // relative

std::size_t nearest(const std::vector<ClassRow>& rows, double d) {
  std::size_t best = rows.size();
  double err = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double e = std::abs(rows[i].diameter - d) / rows[i].diameter;
    if (e < err) {
      err = e;
      best = i;
    }
  }
  return err <= class_tolerance ? best : rows.size();
}

bool below_gap(const PoolCase& c, double d) { return !c.gap || d < *c.gap; }

// The chain particles of a case's events at constant speed, below its gap.
std::vector<double> chain_diameters(const PoolCase& c, std::size_t& not_below) {
  std::vector<double> out;
  for (const PoolEvent& e : c.events) {
    if (!e.primary || e.before_constant_speed) continue;
    for (double d : e.primary->diameters) {
      if (below_gap(c, d)) {
        out.push_back(d);
      } else {
        ++not_below;
      }
    }
  }
  return out;
}

// Per case: chain mean - heap mean against draws from the heap; standardised sum over cases.
void chains_against_heaps(const std::vector<const PoolCase*>& cases, std::size_t permutations, std::uint64_t seed,
                          LargeParticles& out) {
  std::vector<double> total(permutations, 0.0), effects;
  double t = 0.0;
  for (const PoolCase* c : cases) {
    std::size_t ignored = 0;
    const std::vector<double> chain = chain_diameters(*c, ignored);
    std::vector<double> d;
    std::vector<std::size_t> cum;
    double heap_sum = 0.0;
    std::size_t n = 0;
    for (const SizeClassCount& k : c->classes) {
      if (!below_gap(*c, k.diameter) || k.heap == 0) continue;
      d.push_back(k.diameter);
      n += k.heap;
      cum.push_back(n);
      heap_sum += k.diameter * static_cast<double>(k.heap);
    }
    if (chain.empty() || n == 0) continue;
    const double heap_mean = heap_sum / static_cast<double>(n);
    const double s_obs = mean(chain) - heap_mean;
    std::mt19937_64 rng = case_stream(seed, c->name + "|" + c->dir.string() + "|chains");
    std::vector<double> null(permutations);
    for (double& v : null) {
      double sum = 0.0;
      for (std::size_t k = 0; k < chain.size(); ++k) {
        const std::size_t r = index_below(rng, n);
        sum += d[static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), r) - cum.begin())];
      }
      v = sum / static_cast<double>(chain.size()) - heap_mean;
    }
    const double m = mean(null);
    double q = 0.0;
    for (double v : null) q += (v - m) * (v - m);
    const double sd = permutations > 1 ? std::sqrt(q / static_cast<double>(permutations - 1)) : 0.0;
    if (!(sd > 0.0)) continue;  // a heap of one size: nothing to compare
    ++out.chain_cases;
    t += (s_obs - m) / sd;
    for (std::size_t i = 0; i < permutations; ++i) total[i] += (null[i] - m) / sd;
    effects.push_back(s_obs / heap_mean);
  }
  if (out.chain_cases == 0) {
    out.p_chains_larger = out.p_chains_smaller = out.chain_excess = kNaN;
    return;
  }
  out.p_chains_larger = permutation_p(total, t);
  std::vector<double> negated(total.size());
  for (std::size_t i = 0; i < total.size(); ++i) negated[i] = -total[i];
  out.p_chains_smaller = permutation_p(negated, -t);
  out.chain_excess = mean(effects);
  out.chain_excess_interval = bootstrap_mean_interval(effects, 0.95, 9999, seed);
}

}  // namespace

LargeParticles large_particles(const std::vector<const PoolCase*>& cases, std::size_t permutations,
                               std::uint64_t seed) {
  LargeParticles out;
  for (const PoolCase* c : cases) {
    if (c->classes.empty()) continue;
    ++out.cases;
    for (const SizeClassCount& k : c->classes) {
      if (!below_gap(*c, k.diameter)) continue;
      const std::size_t i = nearest(out.rows, k.diameter);
      if (i == out.rows.size()) {
        out.rows.push_back({k.diameter, k.heap, k.layer, 0, 0, 0, 0, 0, 0});
      } else {
        out.rows[i].heap += k.heap;
        out.rows[i].layer += k.layer;
      }
    }
  }
  std::sort(out.rows.begin(), out.rows.end(), [](const ClassRow& a, const ClassRow& b) { return a.diameter < b.diameter; });
  std::vector<double> chain_d;
  for (const PoolCase* c : cases) {
    for (double d : chain_diameters(*c, out.chain_particles_not_below_gap)) {
      chain_d.push_back(d);
      const std::size_t i = nearest(out.rows, d);
      if (i == out.rows.size()) {
        ++out.unclassed;
      } else {
        ++out.rows[i].chains;
      }
    }
  }
  out.chain_particles = chain_d.size();
  std::size_t heap = 0, layer = 0, chains = 0;
  for (const ClassRow& r : out.rows) {
    heap += r.heap;
    layer += r.layer;
    chains += r.chains;
  }
  std::vector<double> heap_d;
  heap_d.reserve(heap);
  for (ClassRow& r : out.rows) {
    r.heap_share = heap ? double(r.heap) / double(heap) : kNaN;
    r.layer_share = layer ? double(r.layer) / double(layer) : kNaN;
    r.chain_share = chains ? double(r.chains) / double(chains) : kNaN;
    r.layer_ratio = r.heap > 0 ? r.layer_share / r.heap_share : kNaN;
    r.chain_ratio = r.heap > 0 ? r.chain_share / r.heap_share : kNaN;
    heap_d.insert(heap_d.end(), r.heap, r.diameter);
  }
  out.particles_mann_whitney_p = mann_whitney_p_greater(chain_d, heap_d);
  chains_against_heaps(cases, permutations, seed, out);

  std::vector<double> lr, cr;
  for (const ClassRow& r : out.rows)
    if (std::isfinite(r.layer_ratio) && std::isfinite(r.chain_ratio)) {
      lr.push_back(r.layer_ratio);
      cr.push_back(r.chain_ratio);
    }
  out.classes_tested = lr.size();
  out.rho = spearman(lr, cr);
  if (std::isfinite(out.rho)) {
    std::mt19937_64 rng(seed);
    std::vector<double> negated, plain, shuffled = cr;
    for (std::size_t k = 0; k < permutations; ++k) {
      shuffle(shuffled, rng);
      const double r = spearman(lr, shuffled);
      plain.push_back(std::isfinite(r) ? r : 0.0);
      negated.push_back(-plain.back());
    }
    out.p_rho_negative = permutation_p(negated, -out.rho);
    out.p_rho_positive = permutation_p(plain, out.rho);
  } else {
    out.p_rho_negative = out.p_rho_positive = kNaN;
  }
  return out;
}

}  // namespace jam::pool
