#include "analysis/pool/large_particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "analysis/pool/statistics.hpp"

namespace jam::pool {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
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
}  // namespace

LargeParticles large_particles(const std::vector<const PoolCase*>& cases, std::size_t permutations,
                               std::uint64_t seed) {
  LargeParticles out;
  for (const PoolCase* c : cases) {
    if (c->classes.empty()) continue;
    ++out.cases;
    for (const SizeClassCount& k : c->classes) {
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
    for (const PoolEvent& e : c->events) {
      if (!e.primary) continue;
      for (double d : e.primary->diameters) {
        chain_d.push_back(d);
        const std::size_t i = nearest(out.rows, d);
        if (i == out.rows.size()) {
          ++out.unclassed;
        } else {
          ++out.rows[i].chains;
        }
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
    r.heap_share = heap ? double(r.heap) / double(heap) : nan;
    r.layer_share = layer ? double(r.layer) / double(layer) : nan;
    r.chain_share = chains ? double(r.chains) / double(chains) : nan;
    r.layer_ratio = r.heap > 0 ? r.layer_share / r.heap_share : nan;
    r.chain_ratio = r.heap > 0 ? r.chain_share / r.heap_share : nan;
    heap_d.insert(heap_d.end(), r.heap, r.diameter);
  }
  out.p_chains_larger = mann_whitney_p_greater(chain_d, heap_d);
  out.p_chains_smaller = mann_whitney_p_greater(heap_d, chain_d);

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
    out.p_rho_negative = out.p_rho_positive = nan;
  }
  return out;
}

}  // namespace jam::pool
