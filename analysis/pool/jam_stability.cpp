#include "analysis/pool/jam_stability.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::pool {

using namespace stats;

namespace {
using schema::kNaN;

// Size ratios of long and short events.
std::pair<std::vector<double>, std::vector<double>> by_class(const std::vector<double>& ratio,
                                                             const std::vector<bool>& is_long) {
  std::pair<std::vector<double>, std::vector<double>> out;
  for (std::size_t i = 0; i < ratio.size(); ++i) (is_long[i] ? out.first : out.second).push_back(ratio[i]);
  return out;
}
}  // namespace

Stability jam_stability(const std::vector<const PoolCase*>& cases, std::size_t permutations, std::uint64_t seed,
                        const StabilityFilter& filter) {
  Stability s;
  s.filter = filter;
  s.permutations = permutations;
  std::vector<double> ratio, duration;
  std::vector<bool> is_long, persistent;
  std::vector<std::vector<std::size_t>> strata;  // event indices per case
  for (const PoolCase* c : cases) {
    std::vector<std::size_t> members;
    for (const PoolEvent& e : c->events) {
      if (!e.primary || !std::isfinite(e.primary->size_ratio) || e.before_constant_speed) continue;
      if (filter.two_particle_only && e.primary->ids.size() != 2) continue;
      members.push_back(ratio.size());
      ratio.push_back(e.primary->size_ratio);
      duration.push_back(e.duration);
      is_long.push_back(e.jam_class == "long");
      persistent.push_back(e.primary->persistent);
      s.points.push_back({c->name, c->base, e.jam_class, e.primary->size_ratio, e.duration, e.primary->largest_to_gap,
                          e.primary->ids.size(), e.primary->persistent});
    }
    if (!members.empty()) {
      strata.push_back(std::move(members));
      ++s.cases;
    }
  }
  const auto [longs, shorts] = by_class(ratio, is_long);
  s.n_long = longs.size();
  s.n_short = shorts.size();
  s.median_long = longs.empty() ? kNaN : median(longs);
  s.median_short = shorts.empty() ? kNaN : median(shorts);
  s.rho = ratio.size() >= 3 ? spearman(ratio, duration) : kNaN;
  s.u = (!longs.empty() && !shorts.empty()) ? mann_whitney_u(longs, shorts) : kNaN;

  const auto [held, fleeting] = by_class(ratio, persistent);
  s.n_persistent = held.size();
  s.n_fleeting = fleeting.size();
  s.median_persistent = held.empty() ? kNaN : median(held);
  s.median_fleeting = fleeting.empty() ? kNaN : median(fleeting);
  s.u_persistent = (!held.empty() && !fleeting.empty()) ? mann_whitney_u(held, fleeting) : kNaN;

  // The estimates that go with the within-case tests.
  {
    double num = 0.0, weight = 0.0;
    std::vector<double> diffs;
    for (const auto& members : strata) {
      std::vector<double> r, d, lr, sr;
      for (std::size_t i : members) {
        r.push_back(ratio[i]);
        d.push_back(duration[i]);
        (is_long[i] ? lr : sr).push_back(ratio[i]);
      }
      if (r.size() >= 3) {
        const double rc = spearman(r, d);
        if (std::isfinite(rc)) {
          num += rc * static_cast<double>(r.size());
          weight += static_cast<double>(r.size());
          ++s.rho_within_cases;
        }
      }
      if (!lr.empty() && !sr.empty()) diffs.push_back(median(lr) - median(sr));
    }
    s.rho_within = weight > 0.0 ? num / weight : kNaN;
    s.long_short_cases = diffs.size();
    s.long_minus_short_per_case = diffs.empty() ? kNaN : median(diffs);
  }

  std::mt19937_64 rng(seed);
  std::vector<double> null_rho, null_u, null_up;
  std::vector<double> d = duration;
  std::vector<bool> l = is_long, q = persistent;
  for (std::size_t k = 0; k < permutations && ratio.size() >= 3; ++k) {
    for (const auto& members : strata) {
      // Fisher-Yates within the case's own events.
      for (std::size_t i = members.size(); i > 1; --i) {
        const std::size_t j = index_below(rng, i);
        std::swap(d[members[i - 1]], d[members[j]]);
        const bool t = l[members[i - 1]];
        l[members[i - 1]] = l[members[j]];
        l[members[j]] = t;
        const bool u = q[members[i - 1]];
        q[members[i - 1]] = q[members[j]];
        q[members[j]] = u;
      }
    }
    if (std::isfinite(s.rho)) null_rho.push_back(spearman(ratio, d));
    if (std::isfinite(s.u)) {
      const auto [pl, ps] = by_class(ratio, l);
      null_u.push_back(mann_whitney_u(pl, ps));
    }
    if (std::isfinite(s.u_persistent)) {
      const auto [ph, pf] = by_class(ratio, q);
      null_up.push_back(mann_whitney_u(ph, pf));
    }
  }
  auto negate = [](std::vector<double> v) {
    for (double& x : v) x = -x;
    return v;
  };
  // A constant series (one event per case) has NaN null values: they count as no evidence.
  for (double& v : null_rho)
    if (!std::isfinite(v)) v = 0.0;
  if (std::isfinite(s.rho) && !null_rho.empty()) {
    s.p_rho = permutation_p(null_rho, s.rho);
    s.p_rho_negative = permutation_p(negate(null_rho), -s.rho);
  } else {
    s.p_rho = s.p_rho_negative = kNaN;
  }
  if (std::isfinite(s.u) && !null_u.empty()) {
    s.p_long_larger = permutation_p(null_u, s.u);
    s.p_long_smaller = permutation_p(negate(null_u), -s.u);
  } else {
    s.p_long_larger = s.p_long_smaller = kNaN;
  }
  if (std::isfinite(s.u_persistent) && !null_up.empty()) {
    s.p_persistent_larger = permutation_p(null_up, s.u_persistent);
    s.p_persistent_smaller = permutation_p(negate(null_up), -s.u_persistent);
  } else {
    s.p_persistent_larger = s.p_persistent_smaller = kNaN;
  }
  return s;
}

}  // namespace jam::pool
