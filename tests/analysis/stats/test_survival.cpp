// Jam-duration survival (survival.hpp) on planted durations: the exponential rate comes back
// inside its exact interval as often as the level says, and the heavier-tail test keeps its
// size under the exponential and has the power to see a Weibull tail of shape 0.7.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/stats/survival.hpp"

namespace test_survival {

using jam::stats::fit_exponential;

std::vector<double> exponential(std::mt19937_64& rng, std::size_t n, double rate, double t0 = 0.0) {
  std::exponential_distribution<double> d(rate);
  std::vector<double> v(n);
  for (double& x : v) x = t0 + d(rng);
  return v;
}

std::vector<double> weibull(std::mt19937_64& rng, std::size_t n, double shape, double scale) {
  std::weibull_distribution<double> d(shape, scale);
  std::vector<double> v(n);
  for (double& x : v) x = d(rng);
  return v;
}

TEST(Survival, TheRateIntervalOfThreeDurationsHasItsClosedForm) {
  // rate * sum(e) ~ Gamma(3, 1), whose CDF is 1 - e^-x (1 + x + x^2 / 2): the interval's ends
  // put 2.5 % below and above.
  const std::vector<double> t{0.002, 0.003, 0.006};  // excesses over t0 = 1 ms: 1, 2, 5 ms
  const auto f = jam::stats::fit_exponential(t, 0.001);
  ASSERT_TRUE(f.has_value());
  const double sum = 0.008;
  EXPECT_NEAR(f->rate, 3.0 / sum, 1e-9);
  const auto cdf = [](double x) { return 1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x); };
  EXPECT_NEAR(cdf(f->rate_lo * sum), 0.025, 1e-10);
  EXPECT_NEAR(cdf(f->rate_hi * sum), 0.975, 1e-10);
}

TEST(Survival, TheSurvivalFunctionStepsAtEachDistinctDuration) {
  const std::vector<double> t{2.0, 1.0, 3.0, 2.0, std::nan("")};
  const auto s = jam::stats::survival_function(t);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].t, 1.0);
  EXPECT_DOUBLE_EQ(s[0].surviving, 0.75);
  EXPECT_DOUBLE_EQ(s[1].surviving, 0.25);
  EXPECT_DOUBLE_EQ(s[2].surviving, 0.0);
  EXPECT_TRUE(jam::stats::survival_function({}).empty());
}

TEST(Survival, APlantedRateIsInsideItsIntervalAsOftenAsTheLevelSays) {
  // 5 ms mean jams above a 0.5 ms detection floor, 40 per case, 2000 cases.
  std::mt19937_64 rng(11);
  const double rate = 200.0, t0 = 5e-4;
  int inside = 0;
  for (int rep = 0; rep < 2000; ++rep) {
    const auto f = fit_exponential(exponential(rng, 40, rate, t0), t0);
    ASSERT_TRUE(f.has_value());
    ASSERT_EQ(f->n, 40u);
    EXPECT_LT(f->rate_lo, f->rate);
    EXPECT_GT(f->rate_hi, f->rate);
    inside += f->rate_lo <= rate && rate <= f->rate_hi;
  }
  std::printf("planted rate inside its 95 %% interval in %d of 2000 cases\n", inside);
  EXPECT_GE(inside, 0.935 * 2000);  // binomial(2000, 0.95): +-3 sd is 0.935..0.965
  EXPECT_LE(inside, 0.965 * 2000);
  // One large case: the MLE is close.
  const auto big = fit_exponential(exponential(rng, 20000, rate, t0), t0);
  EXPECT_NEAR(big->rate, rate, 0.03 * rate);
}

TEST(Survival, TheHeavierTailTestHasItsSizeAndThePowerToSeeAWeibullTail) {
  std::mt19937_64 rng(5);
  int false_alarms = 0, found = 0;
  double shape_sum = 0.0;
  for (int rep = 0; rep < 400; ++rep) {
    const auto e = fit_exponential(exponential(rng, 100, 200.0));
    false_alarms += e->heavier_tail_p < 0.05;
    const auto w = fit_exponential(weibull(rng, 100, 0.7, 5e-3));
    found += w->heavier_tail_p < 0.05;
    shape_sum += w->weibull_shape;
  }
  std::printf("heavier-tail test at 5 %%, n = 100: %d / 400 false alarms, %d / 400 shape-0.7 tails found, mean shape %.3f\n",
              false_alarms, found, shape_sum / 400);
  EXPECT_LE(false_alarms, 0.08 * 400);  // one-sided 5 %: the size holds at n = 100
  EXPECT_GE(found, 0.8 * 400);          // power against shape 0.7 at n = 100
  EXPECT_NEAR(shape_sum / 400, 0.7, 0.03);  // the shape's MLE, nearly unbiased at n = 100
  // A lighter tail (shape 2) is no evidence of a heavier one.
  EXPECT_GT(fit_exponential(weibull(rng, 100, 2.0, 5e-3))->heavier_tail_p, 0.5);
}

TEST(Survival, TooFewDurationsOrBadSettings) {
  EXPECT_FALSE(fit_exponential(std::vector<double>{1e-3, 2e-3}).has_value());
  EXPECT_FALSE(fit_exponential(std::vector<double>{1e-3, 2e-3, 3e-3, 4e-3}, 3.5e-3).has_value());  // 1 above t0
  EXPECT_FALSE(fit_exponential(std::vector<double>{1e-3, 1e-3, 1e-3}, 1e-3).has_value());  // no excess
  EXPECT_THROW(fit_exponential(std::vector<double>{1, 2, 3}, -1.0), std::invalid_argument);
  EXPECT_THROW(fit_exponential(std::vector<double>{1, 2, 3}, 0.0, 1.0), std::invalid_argument);
}

}  // namespace test_survival
