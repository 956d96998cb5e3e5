// The depletion test's power: its size where nothing is planted, the Spearman
// rho a planted copula gives across a dozen classes, the floor that three
// classes put on any p, and the power that tied chain ratios (classes with
// no chain particle) take away.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/pool/depletion_power.hpp"

namespace {

using namespace jam::pool;

// `n` classes with distinct layer ratios falling with size (as on a layer
// that loses its large particles); chain ratios rising, the `zeros` smallest
// classes with no chain particle (chain ratio 0).
LargeParticles depletion_classes(std::size_t n, std::size_t zeros = 0) {
  LargeParticles l;
  for (std::size_t i = 0; i < n; ++i) {
    ClassRow r;
    r.diameter = 1e-4 * (1.0 + 0.1 * static_cast<double>(i));
    r.layer_ratio = 1.4 - 0.07 * static_cast<double>(i) + 0.01 * std::sin(static_cast<double>(i));
    r.chain_ratio = i < zeros ? 0.0 : 0.2 + 0.15 * static_cast<double>(i);
    l.rows.push_back(r);
  }
  return l;
}

DepletionPowerParams depletion_params(std::vector<double> rhos, std::size_t resamples) {
  DepletionPowerParams p;
  p.rhos = std::move(rhos);
  p.resamples = resamples;
  return p;
}

TEST(DepletionPower, NothingPlantedPassesAtAlpha) {
  const auto c = depletion_power(depletion_classes(13), depletion_params({0.0}, 4000));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->events, 13u);
  EXPECT_NEAR(c->detection[0], 0.05, 0.012);  // binomial SE 0.0034
  EXPECT_NEAR(c->realised[0], 0.0, 0.015);
}

// Moran (1948): for a bivariate normal of correlation rho, the expected
// Spearman rho of n pairs is 6 / (pi (n + 1)) [asin rho + (n - 2) asin(rho / 2)].
// Here one variable is fixed at its normal scores, which takes out part of the
// small-sample shrinkage (at n = 13 and rho 0.8 it reads 0.79 against 0.74):
// the check is on many classes, where both tend to (6 / pi) asin(rho / 2).
TEST(DepletionPower, RealisedRhoFollowsMoranForACopula) {
  const std::size_t n = 200;
  for (double rho : {0.4, 0.8}) {
    const auto c = depletion_power(depletion_classes(n), depletion_params({rho}, 400));
    ASSERT_TRUE(c);
    const double moran = 6.0 / (std::numbers::pi * (n + 1.0)) * (std::asin(rho) + (n - 2.0) * std::asin(rho / 2.0));
    EXPECT_NEAR(-c->realised[0], moran, 0.01) << "rho " << rho;
  }
}

// Spearman's rho of n = 13 at its realised value, against the normal theory
// of Fisher's z with variance 1.06 / (n - 3) (Fieller, Hartley & Pearson 1957).
TEST(DepletionPower, PowerFollowsTheNormalTheory) {
  const std::size_t n = 13;
  const auto c = depletion_power(depletion_classes(n), depletion_params({0.6}, 3000));
  ASSERT_TRUE(c);
  const double z = std::atanh(-c->realised[0]) / std::sqrt(1.06 / (n - 3.0));
  const double theory = 0.5 * std::erfc(-(z - 1.6449) / std::numbers::sqrt2);
  EXPECT_NEAR(c->detection[0], theory, 0.08) << "realised " << c->realised[0];
}

TEST(DepletionPower, ThreeClassesCannotReachAlpha) {
  // 3! = 6 orders: no p below 1/6 whatever is planted.
  const auto c = depletion_power(depletion_classes(3), depletion_params({0.9}, 200));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->detection[0], 0.0);
  EXPECT_LT(c->realised[0], -0.5);
  EXPECT_FALSE(c->min_detectable);
  EXPECT_FALSE(depletion_power(depletion_classes(2), depletion_params({0.9}, 10)));
}

TEST(DepletionPower, TiedChainRatiosCostPower) {
  const DepletionPowerParams p = depletion_params({0.5, 0.7, 0.9}, 800);
  const auto plain = depletion_power(depletion_classes(13), p), tied = depletion_power(depletion_classes(13, 8), p);
  ASSERT_TRUE(plain && tied);
  for (std::size_t k = 0; k < p.rhos.size(); ++k) {
    if (k < 2) {
      EXPECT_GT(plain->detection[k], tied->detection[k] + 0.05) << "rho " << p.rhos[k];
    }
    EXPECT_GE(plain->detection[k], tied->detection[k]) << "rho " << p.rhos[k];
    EXPECT_GE(plain->detection[k], k == 0 ? 0.0 : plain->detection[k - 1]);
  }
  ASSERT_TRUE(plain->min_detectable);
  EXPECT_GT(*plain->min_detectable, 0.5);
  EXPECT_LT(*plain->min_detectable, 0.9);
  EXPECT_LT(*plain->min_detectable_realised, -0.4);
}

TEST(DepletionPower, TheSameSeedGivesTheSameCurve) {
  const DepletionPowerParams p = depletion_params({0.3, 0.6}, 100);
  const auto a = depletion_power(depletion_classes(9, 2), p), b = depletion_power(depletion_classes(9, 2), p);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->detection, b->detection);
  EXPECT_EQ(a->realised, b->realised);
}

}  // namespace
