#include <gtest/gtest.h>

#include "sim/scene/kinematic_path.hpp"

using namespace jam;

// The blade timeline of the paper: lift 0.005 s to 400 um, ramp 0.02 s to 80 mm/s, then constant.
TEST(KinematicPath, BladeTimeline) {
  KinematicPath p;
  const double lift = 400e-6, t_lift = 0.005, t_ramp = 0.02, u = 0.08;
  p.segments.push_back({0.0, t_lift, Vec3(0, 0, lift / t_lift), Vec3(0, 0, lift / t_lift)});
  p.segments.push_back({t_lift, t_lift + t_ramp, Vec3::Zero(), Vec3(u, 0, 0)});
  p.segments.push_back({t_lift + t_ramp, std::numeric_limits<double>::infinity(), Vec3(u, 0, 0), Vec3(u, 0, 0)});
  EXPECT_NEAR(p.displacement(t_lift).z(), lift, 1e-15);
  EXPECT_NEAR(p.displacement(t_lift).x(), 0.0, 1e-15);
  EXPECT_NEAR(p.velocity(0.015).x(), 0.5 * u, 1e-15);
  EXPECT_NEAR(p.displacement(t_lift + t_ramp).x(), 0.5 * u * t_ramp, 1e-15);
  EXPECT_NEAR(p.velocity(t_lift + t_ramp).x(), u, 1e-15);
  EXPECT_NEAR(p.displacement(0.3).x(), 0.5 * u * t_ramp + u * (0.3 - t_lift - t_ramp), 1e-14);
  EXPECT_NEAR(p.displacement(0.3).z(), lift, 1e-15);
  EXPECT_EQ(p.velocity(-1.0), Vec3::Zero());
}
