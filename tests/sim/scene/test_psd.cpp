#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/scene/psd.hpp"

using namespace jam;

TEST(Psd, PaperTableSizesAndPercentiles) {
  const auto psd = paper_psd();
  ASSERT_EQ(psd.size(), 13u);
  EXPECT_NEAR(psd[0].diameter, 79.43e-6, 0.01e-6);
  EXPECT_NEAR(psd[12].diameter, 416.9e-6, 0.1e-6);
  double sum = 0.0;
  for (const auto& c : psd) sum += c.fraction;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // Number-based D10/D50/D90 of the paper are 100, 140, 207 um; with 13 classes
  // they land on the nearest classes 104.7, 138.0, 208.9 um.
  const auto d = sample_diameters(psd, 100000, 3);
  EXPECT_NEAR(number_percentile(d, 0.1), 104.7e-6, 0.1e-6);
  EXPECT_NEAR(number_percentile(d, 0.5), 138.0e-6, 0.1e-6);
  EXPECT_NEAR(number_percentile(d, 0.9), 208.9e-6, 0.1e-6);
}

TEST(Psd, SampledCountsHitTargetFractionsExactly) {
  const auto psd = paper_psd();
  for (std::int64_t n : {37, 500, 4321}) {
    const auto d = sample_diameters(psd, n, 11);
    ASSERT_EQ(static_cast<std::int64_t>(d.size()), n);
    std::map<double, std::int64_t> count;
    for (double x : d) ++count[x];
    for (const auto& c : psd)
      // Within one particle of the target for every class, whatever n.
      EXPECT_LE(std::abs(static_cast<double>(count[c.diameter]) - c.fraction * static_cast<double>(n)), 1.0)
          << "n=" << n << " d=" << c.diameter;
  }
}

TEST(Psd, PercentileDefinition) {
  EXPECT_DOUBLE_EQ(number_percentile({4, 1, 3, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(number_percentile({4, 1, 3, 2}, 0.51), 3.0);
  EXPECT_DOUBLE_EQ(number_percentile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(number_percentile({4, 1, 3, 2}, 0.0), 1.0);
}
