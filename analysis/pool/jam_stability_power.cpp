#include "analysis/pool/jam_stability_power.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "analysis/stats/statistics.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::pool {

using namespace stats;

namespace {

struct Events {
  std::vector<double> ratio, duration;
  std::vector<bool> is_long, persistent;
  std::vector<std::vector<std::size_t>> strata;  // event indices per case
};

Events events_of(const Stability& s) {
  Events e;
  std::map<std::string, std::size_t> stratum;
  for (const StabilityPoint& p : s.points) {
    const auto [it, fresh] = stratum.emplace(p.case_name, e.strata.size());
    if (fresh) e.strata.emplace_back();
    e.strata[it->second].push_back(e.ratio.size());
    e.ratio.push_back(p.size_ratio);
    e.duration.push_back(p.duration);
    e.is_long.push_back(p.jam_class == "long");
    e.persistent.push_back(p.persistent);
  }
  return e;
}

template <class T>
void shuffle_within(std::vector<T>& v, const std::vector<std::vector<std::size_t>>& strata, std::mt19937_64& rng) {
  for (const auto& members : strata)
    for (std::size_t i = members.size(); i > 1; --i) {
      const std::size_t j = index_below(rng, i);
      const T t = v[members[i - 1]];
      v[members[i - 1]] = v[members[j]];
      v[members[j]] = t;
    }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
}

double label_sum(const std::vector<double>& rank, const std::vector<bool>& label) {
  double t = 0.0;
  for (std::size_t i = 0; i < rank.size(); ++i)
    if (label[i]) t += rank[i];
  return t;
}

// Pooled Spearman with durations permuted within cases: with both rank
// vectors' multisets fixed, rho is monotone in sum rank_r * rank_d, so that
// sum is the statistic (the same test as jam_stability's, without re-ranking).
// A planting only rearranges durations within cases, and the permutations
// within cases of any such arrangement are the same set: one null serves all,
// drawn large enough that its own tail error does not move the power.
constexpr std::size_t kSharedNull = 9999;
StabilityPowerCurve ratio_duration_curve(const Events& e, const StabilityPowerParams& p) {
  StabilityPowerCurve c;
  c.test = "size_ratio_duration";
  c.effect_unit = "planted within-case copula correlation of size ratio and duration";
  c.effects = p.rhos;
  c.events = e.ratio.size();
  const std::vector<double> rank_r = ranks(e.ratio), rank_d = ranks(e.duration);
  // Within each case: normal scores of its size ratios, and its duration ranks in ascending order.
  std::vector<double> score(e.ratio.size());
  std::vector<std::vector<double>> sorted_d(e.strata.size());
  for (std::size_t s = 0; s < e.strata.size(); ++s) {
    const auto& members = e.strata[s];
    if (members.size() >= 2) ++c.cases;
    std::vector<double> r;
    for (std::size_t i : members) {
      r.push_back(e.ratio[i]);
      sorted_d[s].push_back(rank_d[i]);
    }
    std::sort(sorted_d[s].begin(), sorted_d[s].end());
    const std::vector<double> within = normal_scores(r);
    for (std::size_t k = 0; k < members.size(); ++k) score[members[k]] = within[k];
  }
  std::mt19937_64 rng(p.seed);
  std::vector<double> null(std::max<std::size_t>(p.permutations, kSharedNull)), shuffled = rank_d;
  for (double& v : null) {
    shuffle_within(shuffled, e.strata, rng);
    v = dot(rank_r, shuffled);
  }
  for (std::size_t k = 0; k < p.rhos.size(); ++k) {
    const double rho = p.rhos[k];
    rng.seed(p.seed + 7919 * (k + 1));
    std::size_t hits = 0;
    double realised = 0.0;
    std::size_t realised_n = 0;
    std::vector<double> planted(rank_d.size()), w(rank_d.size());
    for (std::size_t draw = 0; draw < p.resamples; ++draw) {
      for (std::size_t s = 0; s < e.strata.size(); ++s) {
        const auto& members = e.strata[s];
        for (std::size_t i : members) w[i] = rho * score[i] + std::sqrt(1.0 - rho * rho) * normal_draw(rng);
        std::vector<std::size_t> order = members;
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w[a] < w[b]; });
        for (std::size_t j = 0; j < order.size(); ++j) planted[order[j]] = sorted_d[s][j];
        if (members.size() >= 3) {
          std::vector<double> r, d;
          for (std::size_t i : members) {
            r.push_back(e.ratio[i]);
            d.push_back(planted[i]);
          }
          const double rs = spearman(r, d);
          if (std::isfinite(rs)) {
            realised += rs * static_cast<double>(members.size());
            realised_n += members.size();
          }
        }
      }
      if (permutation_p(null, dot(rank_r, planted)) < p.alpha) ++hits;
    }
    c.detection.push_back(static_cast<double>(hits) / static_cast<double>(p.resamples));
    c.realised.push_back(realised_n > 0 ? realised / static_cast<double>(realised_n) : std::nan(""));
  }
  return c;
}

// One case's events and how many of them carry the label.
struct LabelStratum {
  std::vector<std::size_t> members;
  std::size_t labelled = 0;
};

// Sum of rank over a random `labelled`-subset of each stratum (a partial
// Fisher-Yates per case: a permutation of the labels within cases); the
// subsets drawn are marked in `label` when it is given.
double random_label_sum(std::vector<LabelStratum>& strata, const std::vector<double>& rank, std::mt19937_64& rng,
                        std::vector<bool>* label) {
  double t = 0.0;
  for (LabelStratum& s : strata) {
    std::vector<std::size_t>& m = s.members;
    for (std::size_t i = 0; i < s.labelled; ++i) {
      std::swap(m[i], m[i + index_below(rng, m.size() - i)]);
      t += rank[m[i]];
    }
    if (label)
      for (std::size_t i = 0; i < m.size(); ++i) (*label)[m[i]] = i < s.labelled;
  }
  return t;
}

// Mann-Whitney of the labelled group against the rest, labels permuted
// within cases: with the group's size fixed, U is the group's rank sum less a constant.
StabilityPowerCurve label_curve(const Events& e, const std::vector<bool>& labels, const std::string& test,
                                const StabilityPowerParams& p, std::uint64_t stream) {
  StabilityPowerCurve c;
  c.test = test;
  c.effect_unit = "planted factor on the size ratios of the " +
                  std::string(test == "long_short" ? "long jams" : "persistent chains");
  c.effects = p.factors;
  c.events = e.ratio.size();
  std::vector<LabelStratum> strata;
  for (const auto& members : e.strata) {
    LabelStratum s{members, 0};
    for (std::size_t i : members) s.labelled += labels[i] ? 1 : 0;
    if (s.labelled > 0 && s.labelled < members.size()) ++c.cases;  // only these cases can move the statistic
    strata.push_back(std::move(s));
  }
  std::vector<double> null(p.permutations), ratio(e.ratio.size());
  std::vector<bool> l(e.ratio.size());
  for (std::size_t k = 0; k < p.factors.size(); ++k) {
    std::mt19937_64 rng(p.seed + stream + 104729 * (k + 1));
    std::size_t hits = 0;
    double realised = 0.0;
    std::size_t realised_n = 0;
    for (std::size_t draw = 0; draw < p.resamples; ++draw) {
      random_label_sum(strata, e.ratio, rng, &l);
      std::vector<double> in, out;
      for (std::size_t i = 0; i < ratio.size(); ++i) {
        ratio[i] = l[i] ? e.ratio[i] * p.factors[k] : e.ratio[i];
        (l[i] ? in : out).push_back(ratio[i]);
      }
      if (!in.empty() && !out.empty()) {
        realised += median(in) / median(out);
        ++realised_n;
      }
      if (c.cases == 0) continue;
      const std::vector<double> rank = ranks(ratio);
      const double observed = label_sum(rank, l);
      for (double& v : null) v = random_label_sum(strata, rank, rng, nullptr);
      if (permutation_p(null, observed) < p.alpha) ++hits;
    }
    c.detection.push_back(static_cast<double>(hits) / static_cast<double>(p.resamples));
    c.realised.push_back(realised_n > 0 ? realised / static_cast<double>(realised_n) : std::nan(""));
  }
  return c;
}

}  // namespace

double power_at(const StabilityPowerCurve& c, double effect) {
  if (c.effects.empty() || effect < c.effects.front()) return 0.0;
  for (std::size_t k = 1; k < c.effects.size(); ++k)
    if (effect <= c.effects[k]) {
      const double f = (effect - c.effects[k - 1]) / (c.effects[k] - c.effects[k - 1]);
      return c.detection[k - 1] + f * (c.detection[k] - c.detection[k - 1]);
    }
  return c.detection.back();
}

void set_min_detectable(StabilityPowerCurve& c, double target) {
  c.min_detectable.reset();
  c.min_detectable_realised.reset();
  for (std::size_t k = 0; k < c.effects.size(); ++k) {
    if (c.detection[k] < target) continue;
    const double f = k == 0 ? 1.0 : (target - c.detection[k - 1]) / (c.detection[k] - c.detection[k - 1]);
    const double m = k == 0 ? c.effects[0] : c.effects[k - 1] + f * (c.effects[k] - c.effects[k - 1]);
    c.min_detectable = m;
    StabilityPowerCurve as_realised = c;
    as_realised.detection = c.realised;  // the same interpolation, on the realised effects
    const double r = power_at(as_realised, m);
    if (std::isfinite(r)) c.min_detectable_realised = r;
    return;
  }
}

StabilityPower jam_stability_power(const Stability& s, const StabilityPowerParams& p) {
  StabilityPower out;
  out.alpha = p.alpha;
  out.target = p.target;
  out.resamples = p.resamples;
  out.permutations = p.permutations;
  out.method =
      "planted on the study's own events: durations reordered within each case by a Gaussian copula of correlation "
      "rho with the size ratios' normal scores, or labels (long; persistent) shuffled within each case and the "
      "labelled size ratios multiplied by a factor; each planting through the same within-case permutation test (" +
      std::to_string(p.permutations) + " permutations; the size-ratio test's null, the same for every planting, " +
      std::to_string(std::max<std::size_t>(p.permutations, kSharedNull)) + "; one-sided, p < " + schema::p_number(p.alpha) +
      "); power = share of " + std::to_string(p.resamples) +
      " plantings that pass; smallest detectable effect: where the power reaches " +
      schema::p_number(p.target) + " (linear between grid points)";
  const Events e = events_of(s);
  if (e.ratio.size() < 3) return out;
  for (StabilityPowerCurve c : {ratio_duration_curve(e, p), label_curve(e, e.is_long, "long_short", p, 31),
                                label_curve(e, e.persistent, "persistent", p, 57)}) {
    set_min_detectable(c, p.target);
    out.curves.push_back(std::move(c));
  }
  return out;
}

}  // namespace jam::pool
