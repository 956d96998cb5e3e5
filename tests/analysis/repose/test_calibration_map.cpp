// The calibration map on synthetic sweeps with known answers: the per-point mean, sd and
// Student-t interval, where the mean crosses the target and over which range the target
// stays inside the interval, two inputs, and model choices that have no curve.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/stats/statistics.hpp"
#include "analysis/repose/calibration_map.hpp"

using namespace jam;
using namespace jam::repose;

namespace test_calibration_map {

CalibrationPoint point(const std::vector<std::pair<std::string, std::string>>& values, std::vector<double> angles,
                       double density = 1500.0) {
  CalibrationPoint p;
  p.values = values;
  for (const auto& [k, v] : values) p.name += k + "-" + v;
  std::int64_t seed = 1;
  for (double a : angles) {
    CalibrationRun r;
    r.seed = seed++;
    r.done = true;
    r.angle_deg = a;
    r.bulk_density = density + a;
    r.end = "at_rest";
    r.particles = 5000;
    p.runs.push_back(r);
  }
  return p;
}


TEST(CalibrationMap, StudentQuantilesAreTheTablesAndTheExpansion) {
  EXPECT_DOUBLE_EQ(stats::student_t_975(2), 4.303);
  EXPECT_DOUBLE_EQ(stats::student_t_975(30), 2.042);
  EXPECT_NEAR(stats::student_t_975(40), 2.0211, 2e-4);
  EXPECT_NEAR(stats::student_t_975(120), 1.9799, 2e-4);
  EXPECT_TRUE(std::isnan(stats::student_t_975(0)));
}

TEST(CalibrationMap, OneInputCrossesTheTargetWithItsInterval) {
  CalibrationMap m;
  m.keys = {"rolling_friction"};
  m.target_angle = 42.0;
  m.points = {point({{"rolling_friction", "0.4"}}, {29, 30, 31}), point({{"rolling_friction", "0.8"}}, {39, 40, 41}),
              point({{"rolling_friction", "1.2"}}, {49, 50, 51})};
  summarise_calibration(m);
  const CalibrationPoint& mid = m.points[1];
  EXPECT_EQ(mid.n, 3u);
  EXPECT_DOUBLE_EQ(mid.angle_mean, 40.0);
  EXPECT_NEAR(mid.angle_sd, 1.0, 1e-12);
  const double half = 4.303 / std::sqrt(3.0);
  EXPECT_NEAR(mid.ci_low, 40.0 - half, 1e-12);
  EXPECT_NEAR(mid.density_mean, 1540.0, 1e-9);
  ASSERT_TRUE(mid.reproduces.has_value());
  EXPECT_TRUE(*mid.reproduces);        // 42 is inside 40 +/- 2.48
  EXPECT_FALSE(mid.within_one_sd);     // but 2 sd away
  EXPECT_FALSE(*m.points[0].reproduces);
  ASSERT_EQ(m.iso.size(), 1u);
  EXPECT_NEAR(m.iso[0].value, 0.8 + 0.2 * 0.4, 1e-12);
  // The interval of the mean reaches 42 from (42 - half) to (42 + half) on the line.
  // Every point has sd 1 over 3 seeds: the pooled SD is 1 with 6 degrees of freedom, and
  // the bars use it, t(6) = 2.447 in place of t(2) = 4.303.
  EXPECT_NEAR(m.pooled_sd, 1.0, 1e-12);
  EXPECT_EQ(m.pooled_df, 6u);
  EXPECT_TRUE(m.iso_bars_pooled);
  const double pooled_half = 2.447 / std::sqrt(3.0);
  EXPECT_NEAR(mid.pooled_low, 40.0 - pooled_half, 1e-12);
  ASSERT_TRUE(mid.reproduces_pooled.has_value());
  EXPECT_FALSE(*mid.reproduces_pooled);  // 42 lies outside 40 +/- 1.41, inside its own 40 +/- 2.48
  ASSERT_TRUE(m.iso[0].low && m.iso[0].high);
  EXPECT_NEAR(*m.iso[0].low, 0.8 + (2.0 - pooled_half) / 10.0 * 0.4, 0.003);
  EXPECT_NEAR(*m.iso[0].high, 0.8 + (2.0 + pooled_half) / 10.0 * 0.4, 0.003);
  const auto j = calibration_json(m);
  EXPECT_EQ(j["format"], "jamscope.calibration/1");
  EXPECT_DOUBLE_EQ(j["points"][1]["values"]["rolling_friction"].get<double>(), 0.8);
  EXPECT_EQ(j["points"][1]["reproduces_target"], true);
  EXPECT_FALSE(calibration_png(m).empty());
  EXPECT_NE(calibration_runs_csv(m).find("0.8,2,1,40,"), std::string::npos) << calibration_runs_csv(m);
}

TEST(CalibrationMap, TwoInputsGiveACurveAndAGridThatMissesTheTargetSaysSo) {
  CalibrationMap m;
  m.keys = {"rolling_friction", "surface_energy"};
  // At Gamma = 4 mJ/m2 the angle rises 30 -> 50 over mu_r 0.4 -> 1.2; at 8 mJ/m2 it is
  // 5 degrees higher; at 12 mJ/m2 it never comes down to 42.
  for (const auto& [g, shift] : std::vector<std::pair<std::string, double>>{{"0.004", 0.0}, {"0.008", 5.0}, {"0.012", 20.0}})
    for (const auto& [mu, a] : std::vector<std::pair<std::string, double>>{{"0.4", 30.0}, {"0.8", 40.0}, {"1.2", 50.0}})
      m.points.push_back(point({{"rolling_friction", mu}, {"surface_energy", g}}, {a + shift - 1, a + shift, a + shift + 1}));
  summarise_calibration(m);
  // Along mu_r at each Gamma, then along Gamma at each mu_r.
  ASSERT_EQ(m.iso.size(), 4u);
  EXPECT_EQ(m.iso[0].along, 0u);
  EXPECT_NEAR(*m.iso[0].level, 0.004, 1e-15);
  EXPECT_NEAR(m.iso[0].value, 0.88, 1e-12);
  EXPECT_NEAR(m.iso[1].value, 0.4 + 0.7 * 0.4, 1e-12);  // 35 -> 45 over 0.4 -> 0.8: 42 at 0.68
  EXPECT_EQ(m.iso[2].along, 1u);
  EXPECT_NEAR(*m.iso[2].level, 0.4, 1e-15);
  EXPECT_NEAR(m.iso[2].value, 0.008 + 7.0 / 15.0 * 0.004, 1e-12);  // 35 -> 50 over 8 -> 12 mJ/m2
  EXPECT_EQ(m.iso[3].along, 1u);
  EXPECT_NEAR(*m.iso[3].level, 0.8, 1e-15);
  EXPECT_NEAR(m.iso[3].value, 0.004 + 0.4 * 0.004, 1e-12);  // 40 -> 45 over 4 -> 8 mJ/m2
  ASSERT_EQ(m.notes.size(), 2u);
  EXPECT_NE(m.notes[0].find("does not cross 42.0 deg over rolling_friction at surface_energy = 0.012"), std::string::npos)
      << m.notes[0];
  EXPECT_NE(m.notes[1].find("does not cross 42.0 deg over surface_energy at rolling_friction = 1.2"), std::string::npos)
      << m.notes[1];
  const nlohmann::json j = calibration_json(m);
  EXPECT_EQ(j["iso_target"][3]["along"], "surface_energy");
  EXPECT_EQ(j["iso_target"][3]["at"], "rolling_friction");
  EXPECT_FALSE(calibration_png(m).empty());
}

TEST(CalibrationMap, RunsWhoseFunnelArchedAreLeftOut) {
  CalibrationMap m;
  m.keys = {"point"};
  m.points = {point({{"point", "sticky"}}, {30, 8, 23, 41})};
  m.points[0].runs[1].retained_in_funnel = 4300;  // an arch: most of the fill stayed up
  m.points[0].runs[2].retained_in_funnel = 251;   // just over 5 %
  m.points[0].runs[3].end = "max_time";           // never at rest
  summarise_calibration(m);
  EXPECT_EQ(m.points[0].n, 1u);
  EXPECT_EQ(m.points[0].clogged, 3u);
  EXPECT_DOUBLE_EQ(m.points[0].angle_mean, 30.0);
  EXPECT_FALSE(m.points[0].reproduces.has_value());
  bool noted = false;
  for (const auto& n : m.notes) noted = noted || n.find("sticky: 3 of 4 runs left out") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_EQ(calibration_json(m)["points"][0]["runs_left_out"], 3);
}

// A point of 2 seeds alone has t(1) = 12.7; pooled over the map's points its interval
// uses every point's scatter. One point with all the degrees of freedom gains nothing, so
// the bars keep its own interval.
TEST(CalibrationMap, TheSeedSdIsPooledOverPointsOnlyWhenThatAddsDegreesOfFreedom) {
  CalibrationMap m;
  m.keys = {"rolling_friction"};
  m.points = {point({{"rolling_friction", "0.4"}}, {35, 37}), point({{"rolling_friction", "0.8"}}, {40, 44}),
              point({{"rolling_friction", "1.2"}}, {45, 45})};
  summarise_calibration(m);
  // s^2 = 2, 8, 0 with 1 degree of freedom each: pooled sqrt(10 / 3).
  EXPECT_NEAR(m.pooled_sd, std::sqrt(10.0 / 3.0), 1e-12);
  EXPECT_EQ(m.pooled_df, 3u);
  EXPECT_TRUE(m.iso_bars_pooled);
  const CalibrationPoint& mid = m.points[1];
  EXPECT_NEAR(mid.ci_high - mid.angle_mean, 12.706 * (2.0 * std::sqrt(2.0)) / std::sqrt(2.0), 1e-9);  // sd 2 sqrt 2
  EXPECT_NEAR(mid.pooled_high - mid.angle_mean, 3.182 * std::sqrt(10.0 / 3.0) / std::sqrt(2.0), 1e-3);
  EXPECT_EQ(calibration_json(m)["pooled_seed_sd"]["df"], 3);

  CalibrationMap one;
  one.keys = {"rolling_friction"};
  one.points = {point({{"rolling_friction", "0.4"}}, {35}), point({{"rolling_friction", "0.8"}}, {40, 44, 42})};
  summarise_calibration(one);
  EXPECT_EQ(one.pooled_df, 2u);
  EXPECT_FALSE(one.iso_bars_pooled);
  // Pooled over one point, the interval is that point's own.
  EXPECT_NEAR(one.points[1].pooled_high, one.points[1].ci_high, 1e-12);
}

TEST(CalibrationMap, ModelChoicesHaveNoCurveAndTooFewSeedsNoInterval) {
  CalibrationMap m;
  m.keys = {"point"};
  m.points = {point({{"point", "default"}}, {24, 26, 25}), point({{"point", "friction_limit-offset"}}, {41}),
              point({{"point", "rolling_limit-offset"}}, {})};
  summarise_calibration(m);
  EXPECT_TRUE(m.iso.empty());
  ASSERT_FALSE(m.notes.empty());
  EXPECT_NE(m.notes[0].find("not numeric"), std::string::npos);
  EXPECT_FALSE(*m.points[0].reproduces);
  EXPECT_FALSE(m.points[1].reproduces.has_value());  // one seed: no interval
  EXPECT_TRUE(std::isnan(m.points[1].angle_sd));
  EXPECT_EQ(m.points[2].n, 0u);
  const auto j = calibration_json(m);
  EXPECT_TRUE(j["points"][2]["angle_deg"]["mean"].is_null());
  EXPECT_FALSE(calibration_png(m).empty());
}

}  // namespace test_calibration_map
