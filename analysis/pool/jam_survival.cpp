#include "analysis/pool/jam_survival.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace jam::pool {

namespace {

struct CaseDurations {
  std::vector<double> durations;
  std::size_t censored = 0;
};

CaseDurations durations_of(const PoolCase& c) {
  CaseDurations out;
  // The signal's last sample; without signal.csv no event can be judged cut.
  const double last = c.time.empty() ? std::numeric_limits<double>::infinity() : c.time.back();
  for (const PoolEvent& e : c.events) {
    if (e.before_constant_speed || !std::isfinite(e.duration)) continue;
    if (e.t_end >= last) {
      ++out.censored;
      continue;
    }
    out.durations.push_back(e.duration);
  }
  return out;
}

void finish(SurvivalGroup& g, const SurvivalParams& p) {
  std::sort(g.durations.begin(), g.durations.end());
  g.survival = stats::survival_function(g.durations);
  g.fit = stats::fit_exponential(g.durations, p.floor, p.level);
}

}  // namespace

SurvivalPool jam_survival(const std::vector<const PoolCase*>& cases, const SurvivalParams& params) {
  if (!(std::isfinite(params.floor) && params.floor >= 0.0))
    throw std::invalid_argument("--survival-floor: expected a finite duration >= 0 [s]");
  if (!(params.level > 0.0 && params.level < 1.0)) throw std::invalid_argument("survival level: expected 0 < level < 1");
  SurvivalPool out;
  out.params = params;
  out.all.name = "all";
  std::map<std::string, SurvivalGroup> bases;
  for (const PoolCase* c : cases) {
    if (!c->signal_available) continue;
    const CaseDurations d = durations_of(*c);
    SurvivalGroup g;
    g.name = c->name;
    g.base = c->base;
    g.cases = 1;
    g.censored = d.censored;
    g.durations = d.durations;
    finish(g, params);
    SurvivalGroup& b = bases[c->base];
    b.name = b.base = c->base;
    for (SurvivalGroup* into : {&b, &out.all}) {
      into->cases += 1;
      into->censored += d.censored;
      into->durations.insert(into->durations.end(), d.durations.begin(), d.durations.end());
    }
    out.per_case.push_back(std::move(g));
  }
  for (auto& [name, g] : bases) {
    finish(g, params);
    out.by_base.push_back(std::move(g));
  }
  finish(out.all, params);

  // One rate per case against one for all, over the cases that have a fit.
  double n_all = 0.0, exposure = 0.0, per_case = 0.0;
  for (const SurvivalGroup& g : out.per_case) {
    if (!g.fit) continue;
    const auto n = static_cast<double>(g.fit->n);
    n_all += n;
    exposure += n / g.fit->rate;
    per_case += n * std::log(g.fit->rate);
    ++out.heterogeneity_cases;
  }
  if (out.heterogeneity_cases >= 2) {
    const double lr = std::max(0.0, 2.0 * (per_case - n_all * std::log(n_all / exposure)));
    out.heterogeneity_lr = lr;
    const boost::math::chi_squared chi2(static_cast<double>(out.heterogeneity_cases - 1));
    out.heterogeneity_p = boost::math::cdf(boost::math::complement(chi2, lr));
  }
  return out;
}

}  // namespace jam::pool
