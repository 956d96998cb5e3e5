// The stability tests' power: the size of the test where nothing is planted,
// the power the normal theory gives where a correlation is, and a factor on
// long jams' size ratios that a study of realistic size can or cannot see.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "analysis/pool/jam_stability_power.hpp"

namespace {

using namespace jam::pool;

// Events of `cases` cases, `per_case` each, every `long_every`-th one long
// and every 3rd persistent; size ratios 1 + a lognormal excess (median about
// 1.3, as in the paper-scale studies), durations exponential: no relation.
Stability events(std::size_t cases, std::size_t per_case, std::size_t long_every, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::lognormal_distribution<double> excess(std::log(0.3), 0.6);
  std::exponential_distribution<double> duration(1.0 / 2e-3);
  Stability s;
  for (std::size_t c = 0; c < cases; ++c)
    for (std::size_t k = 0; k < per_case; ++k) {
      StabilityPoint p;
      p.case_name = "case" + std::to_string(c);
      p.jam_class = k % long_every == 0 ? "long" : "short";
      p.size_ratio = 1.0 + excess(rng);
      p.duration = duration(rng);
      p.persistent = k % 3 == 1;
      s.points.push_back(p);
    }
  return s;
}

const StabilityPowerCurve& curve(const StabilityPower& p, const std::string& test) {
  for (const StabilityPowerCurve& c : p.curves)
    if (c.test == test) return c;
  throw std::runtime_error("no curve " + test);
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(StabilityPower, NothingPlantedPassesAtAlpha) {
  StabilityPowerParams p;
  p.rhos = {0.0};
  p.factors = {1.0};
  p.resamples = 600;
  p.permutations = 199;
  const StabilityPower sp = jam_stability_power(events(4, 20, 3, 11), p);
  ASSERT_EQ(sp.curves.size(), 3u);
  // 600 plantings: the binomial SD of a rate of 0.05 is 0.009.
  for (const StabilityPowerCurve& c : sp.curves) {
    EXPECT_NEAR(c.detection[0], 0.05, 0.03) << c.test;
    EXPECT_FALSE(c.min_detectable) << c.test;
  }
  EXPECT_NEAR(curve(sp, "size_ratio_duration").realised[0], 0.0, 0.03);
  EXPECT_NEAR(curve(sp, "long_short").realised[0], 1.0, 0.05);
}

// One case of 90 events and a copula correlation of 0.3 (Spearman about
// (6/pi) asin(0.15) = 0.287): Fisher's z with the Spearman variance
// 1.06 / (n - 3) gives a one-sided power at 0.05 of about 0.85.
TEST(StabilityPower, SpearmanPowerMatchesTheNormalTheory) {
  StabilityPowerParams p;
  p.rhos = {0.3};
  p.resamples = 400;
  p.permutations = 999;
  p.factors = {1.5};
  const StabilityPower sp = jam_stability_power(events(1, 90, 3, 12), p);
  const StabilityPowerCurve& c = curve(sp, "size_ratio_duration");
  EXPECT_NEAR(c.realised[0], 6.0 / M_PI * std::asin(0.15), 0.02);
  const double expected = normal_cdf(std::atanh(c.realised[0]) * std::sqrt(87.0 / 1.06) - 1.6449);
  EXPECT_NEAR(c.detection[0], expected, 0.07) << "normal theory " << expected;
  EXPECT_EQ(c.cases, 1u);
  EXPECT_EQ(c.events, 90u);
}

// The paper's Fig. 7 (2 against 1.3: a factor of 1.5) is plain in 120 events
// and out of reach in 6.
TEST(StabilityPower, ThePapersFactorNeedsEvents) {
  StabilityPowerParams p;
  p.resamples = 300;
  p.permutations = 499;
  const StabilityPower many = jam_stability_power(events(4, 30, 3, 13), p);
  const StabilityPowerCurve& m = curve(many, "long_short");
  EXPECT_GT(power_at(m, 1.5), 0.95);
  ASSERT_TRUE(m.min_detectable);
  EXPECT_LT(*m.min_detectable, 1.3);
  EXPECT_EQ(m.cases, 4u);
  // The detection grows with the factor (within the binomial noise of 300 plantings).
  for (std::size_t k = 1; k < m.detection.size(); ++k) EXPECT_GE(m.detection[k], m.detection[k - 1] - 0.05);
  // The realised ratio of medians follows the planted factor.
  EXPECT_NEAR(m.realised[4] / m.realised[0], 1.5 / 1.1, 0.1);

  const StabilityPower few = jam_stability_power(events(1, 6, 3, 14), p);
  const StabilityPowerCurve& f = curve(few, "long_short");
  EXPECT_LT(power_at(f, 1.5), 0.5);
  if (f.min_detectable) {
    EXPECT_GT(*f.min_detectable, *m.min_detectable);
  }
}

// A case whose events are all long (or all short) cannot move a test whose
// labels are permuted within cases: power 0, and said so by its case count.
TEST(StabilityPower, CasesOfOneClassCannotMoveTheTest) {
  StabilityPowerParams p;
  p.resamples = 50;
  p.permutations = 99;
  const StabilityPower sp = jam_stability_power(events(3, 10, 1, 15), p);  // every event long
  const StabilityPowerCurve& c = curve(sp, "long_short");
  EXPECT_EQ(c.cases, 0u);
  for (double d : c.detection) EXPECT_EQ(d, 0.0);
  EXPECT_FALSE(c.min_detectable);
  EXPECT_TRUE(jam_stability_power(events(1, 2, 3, 16), p).curves.empty());
}

TEST(StabilityPower, SameSeedSameCurves) {
  StabilityPowerParams p;
  p.resamples = 40;
  p.permutations = 99;
  const Stability s = events(3, 12, 3, 17);
  const StabilityPower a = jam_stability_power(s, p), b = jam_stability_power(s, p);
  for (std::size_t k = 0; k < a.curves.size(); ++k) EXPECT_EQ(a.curves[k].detection, b.curves[k].detection);
}

}  // namespace
