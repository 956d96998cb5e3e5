// Jam survival over pooled cases (jam_survival.hpp) and the measures against the gap
// (layer_vs_gap.hpp), on cases built in memory with planted answers: an exponential rate
// comes back inside its interval per base and pooled, events before constant speed and
// events cut by the end of the run stay out, the test of one rate for all cases holds its
// level and finds rates 4x apart, and the jam frequency's Poisson interval is the textbook's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "analysis/pool/jam_survival.hpp"
#include "analysis/pool/layer_vs_gap.hpp"

namespace test_jam_survival {

using namespace jam;

// A case whose jams at constant speed last t0 + Exp(rate), with one early event (during the
// blade's acceleration) and one cut by the end of the signal, both far longer than the rest.
pool::PoolCase exponential_case(const std::string& name, const std::string& base, double rate, std::size_t jams,
                                std::mt19937_64& rng) {
  pool::PoolCase c;
  c.name = name;
  c.base = base;
  c.signal_available = true;
  c.time = {0.0, 1.0};  // the signal ends at 1 s
  std::exponential_distribution<double> excess(rate);
  for (std::size_t k = 0; k < jams; ++k) {
    pool::PoolEvent e;
    e.t_start = 0.1 + 0.8 * static_cast<double>(k) / static_cast<double>(jams);
    e.duration = 1e-3 + excess(rng);
    e.t_end = e.t_start + e.duration;
    c.events.push_back(e);
  }
  pool::PoolEvent early;
  early.before_constant_speed = true;
  early.t_start = 0.0;
  early.duration = 0.05;
  early.t_end = 0.05;
  c.events.push_back(early);
  pool::PoolEvent cut;
  cut.t_start = 0.95;
  cut.duration = 0.05;
  cut.t_end = 1.0;
  c.events.push_back(cut);
  return c;
}

std::vector<const pool::PoolCase*> pointers(const std::vector<pool::PoolCase>& cases) {
  std::vector<const pool::PoolCase*> p;
  for (const auto& c : cases) p.push_back(&c);
  return p;
}

TEST(JamSurvival, EarlyAndCutEventsStayOutAndEachGroupIsFitted) {
  std::mt19937_64 rng(5);
  std::vector<pool::PoolCase> cases;
  for (int k = 0; k < 8; ++k)
    cases.push_back(exponential_case("c" + std::to_string(k), k % 2 ? "smooth" : "rough", 250.0, 30, rng));
  const pool::SurvivalPool s = pool::jam_survival(pointers(cases), {});
  EXPECT_EQ(s.all.cases, 8u);
  EXPECT_EQ(s.all.durations.size(), 240u);  // the early and the cut events stay out
  EXPECT_EQ(s.all.censored, 8u);
  ASSERT_TRUE(s.all.fit.has_value());
  EXPECT_EQ(s.all.fit->n, 240u);
  ASSERT_EQ(s.by_base.size(), 2u);
  for (const auto& b : s.by_base) {
    ASSERT_TRUE(b.fit.has_value()) << b.name;
    EXPECT_EQ(b.cases, 4u);
    EXPECT_EQ(b.fit->n, 120u);
  }
  EXPECT_EQ(s.per_case.size(), 8u);
  EXPECT_EQ(s.heterogeneity_cases, 8u);
  ASSERT_TRUE(s.heterogeneity_p.has_value());
  // The survival function steps down to 0 at the longest jam.
  ASSERT_FALSE(s.all.survival.empty());
  EXPECT_DOUBLE_EQ(s.all.survival.back().surviving, 0.0);
  EXPECT_THROW(pool::jam_survival(pointers(cases), {-1.0, 0.95}), std::invalid_argument);
}

TEST(JamSurvival, ThePooledAndPerBaseIntervalsCoverThePlantedRate) {
  // 400 pools of 8 cases x 30 jams at 250 /s: the 95 % intervals, pooled and per base, hold
  // the planted rate in 95 % of the pools, within 3 standard errors (367 .. 393 of 400).
  std::mt19937_64 rng(21);
  int pooled = 0, per_base = 0;
  for (int k = 0; k < 400; ++k) {
    std::vector<pool::PoolCase> cases;
    for (int c = 0; c < 8; ++c) cases.push_back(exponential_case("c", c % 2 ? "smooth" : "rough", 250.0, 30, rng));
    const pool::SurvivalPool s = pool::jam_survival(pointers(cases), {});
    ASSERT_TRUE(s.all.fit.has_value());
    pooled += s.all.fit->rate_lo < 250.0 && s.all.fit->rate_hi > 250.0 ? 1 : 0;
    per_base += s.by_base[0].fit->rate_lo < 250.0 && s.by_base[0].fit->rate_hi > 250.0 ? 1 : 0;
  }
  EXPECT_GE(pooled, 367);
  EXPECT_LE(pooled, 393);
  EXPECT_GE(per_base, 367);
  EXPECT_LE(per_base, 393);
}

TEST(JamSurvival, OneRateForAllHoldsItsLevelAndSeesRatesFourTimesApart) {
  // 300 pools of 8 cases x 20 jams with one rate: the likelihood-ratio test rejects at
  // about its 5 % (within 3 standard errors of 15 in 300).
  std::mt19937_64 rng(9);
  int rejected = 0;
  for (int k = 0; k < 300; ++k) {
    std::vector<pool::PoolCase> cases;
    for (int c = 0; c < 8; ++c) cases.push_back(exponential_case("c", "rough", 300.0, 20, rng));
    const pool::SurvivalPool s = pool::jam_survival(pointers(cases), {});
    ASSERT_TRUE(s.heterogeneity_p.has_value());
    rejected += *s.heterogeneity_p < 0.05 ? 1 : 0;
  }
  EXPECT_GE(rejected, 4);
  EXPECT_LE(rejected, 26);
  // Half the cases at 100 /s and half at 400 /s are told apart.
  std::vector<pool::PoolCase> cases;
  for (int c = 0; c < 8; ++c) cases.push_back(exponential_case("c", "rough", c < 4 ? 100.0 : 400.0, 20, rng));
  const pool::SurvivalPool s = pool::jam_survival(pointers(cases), {});
  ASSERT_TRUE(s.heterogeneity_p.has_value());
  EXPECT_LT(*s.heterogeneity_p, 1e-4);
}

TEST(LayerVsGap, JamFrequencyHasTheExactPoissonIntervalAndSeedsPool) {
  // Two seeds at 1.5 D90 on a rough base, 2 and 2 jams over 5 mm each: 4 jams in 10 mm, whose
  // exact 95 % interval is [1.0899, 10.2416] / 10 mm (Garwood). A smooth case with no jam in
  // 10 mm: 0 .. 3.6889 / 10 mm. A case without a gap is left out.
  std::vector<pool::PoolCase> cases(4);
  std::vector<pool::CaseRegime> regimes(4);
  for (int k = 0; k < 4; ++k) {
    cases[k].name = "c" + std::to_string(k);
    cases[k].base = k < 2 ? "rough" : "smooth";
    cases[k].x_min = 0.0;
    cases[k].x_max = k < 2 ? 5e-3 : 10e-3;
    cases[k].empty_fraction = 0.2 + 0.1 * k;
    regimes[k].gap_over_d90 = k == 3 ? std::nan("") : 1.5 + 1e-9 * k;
    regimes[k].jams_on_layer = k < 2 ? 2 : 0;
    regimes[k].jam_rate = static_cast<double>(regimes[k].jams_on_layer) / cases[k].x_max;
  }
  cases[0].quality.laguerre_mean = 0.50;
  cases[1].quality.laguerre_mean = 0.54;
  const std::vector<pool::GapRow> rows = pool::layer_vs_gap(pointers(cases), regimes);
  ASSERT_EQ(rows.size(), 2u);
  const pool::GapRow& rough = rows[0];
  EXPECT_EQ(rough.base, "rough");
  EXPECT_EQ(rough.cases, 2u);
  EXPECT_EQ(rough.jams, 4u);
  ASSERT_TRUE(rough.per_mm && rough.per_mm_lo && rough.per_mm_hi);
  EXPECT_NEAR(*rough.per_mm, 0.4, 1e-12);
  EXPECT_NEAR(*rough.per_mm_lo, 0.10899, 1e-5);
  EXPECT_NEAR(*rough.per_mm_hi, 1.02416, 1e-5);
  ASSERT_TRUE(rough.laguerre_mean.mean && rough.laguerre_mean.sd);
  EXPECT_NEAR(*rough.laguerre_mean.mean, 0.52, 1e-12);
  EXPECT_NEAR(*rough.laguerre_mean.sd, std::sqrt(0.0008), 1e-12);
  EXPECT_NEAR(*rough.empty.mean, 0.25, 1e-12);
  EXPECT_FALSE(rough.patch_mean_length.mean.has_value());
  const pool::GapRow& smooth = rows[1];
  EXPECT_EQ(smooth.cases, 1u);
  EXPECT_DOUBLE_EQ(*smooth.per_mm_lo, 0.0);
  EXPECT_NEAR(*smooth.per_mm_hi, 0.36889, 1e-5);
  EXPECT_FALSE(smooth.empty.sd.has_value());
}

}  // namespace test_jam_survival
