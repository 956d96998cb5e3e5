// The spreading case: heap sizes, blade timeline, base types, deposition and
// the checks made before any work starts.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/schema/errors.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/neighbor_list.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/core/world.hpp"

using namespace jam;

TEST(SpreadingCase, HeapSizesHitThePsdFractions) {
  for (const char* preset : {"smoke", "quick"}) {
    const SpreadingCase c = spreading_preset(preset);
    const Scene s = build_spreading_scene(c);
    ASSERT_EQ(static_cast<int>(s.particles.size()), c.heap_particles);
    std::map<long, int> count;
    for (const auto& p : s.particles) ++count[std::lround(2e9 * p.radius)];
    for (const auto& k : c.psd)
      EXPECT_LE(std::abs(count[std::lround(1e9 * k.diameter)] - k.fraction * c.heap_particles), 1.0)
          << preset << " d=" << k.diameter;
  }
}

TEST(SpreadingCase, BladeFollowsTheTimeline) {
  SpreadingCase c = spreading_preset("smoke");
  c.gap_height = 300e-6;
  const Scene s = build_spreading_scene(c);
  const SpreadingLayout l = spreading_layout(c);
  World w = make_world(s);
  const auto at = [&](double t) {
    w.time = t;
    update_walls(w);
    return std::pair{w.walls[1].lower() , w.walls[1].velocity};
  };
  const double t0 = l.lift_start_time, u = c.blade_speed, th = c.blade_thickness;
  // After the 0.005 s lift: bottom at the gap height, not yet moving in x.
  auto [p1, v1] = at(t0 + 0.005);
  EXPECT_NEAR(p1.z(), c.gap_height, 0.01 * c.gap_height);
  EXPECT_NEAR(p1.x() + th, l.blade_start_x, 1e-12);
  // After the 0.02 s ramp: at U, having covered U t / 2.
  auto [p2, v2] = at(t0 + 0.025);
  EXPECT_NEAR(v2.x(), u, 0.01 * u);
  EXPECT_NEAR(p2.x() + th - l.blade_start_x, 0.5 * u * 0.02, 0.01 * 0.5 * u * 0.02);
  EXPECT_NEAR(p2.z(), c.gap_height, 0.01 * c.gap_height);
  // Later: constant speed, x = U t - th from the constant-speed start.
  const double t3 = t0 + 0.025 + 0.01;
  auto [p3, v3] = at(t3);
  EXPECT_NEAR(v3.x(), u, 0.01 * u);
  EXPECT_NEAR(p3.x() + th - l.blade_start_x, 0.5 * u * 0.02 + u * 0.01, 0.01 * (0.5 * u * 0.02 + u * 0.01));
  // Halfway through the lift and the ramp.
  EXPECT_NEAR(at(t0 + 0.0025).first.z(), 0.5 * c.gap_height, 0.01 * c.gap_height);
  EXPECT_NEAR(at(t0 + 0.015).second.x(), 0.5 * u, 0.01 * u);
}

TEST(SpreadingCase, SmoothBaseIsAPlaneAndRoughBaseHasTheReportedRa) {
  SpreadingCase c = spreading_preset("smoke");
  c.base = BaseType::smooth;
  const Scene smooth = build_spreading_scene(c);
  EXPECT_EQ(smooth.walls[0].kind, WallKind::plane);
  EXPECT_EQ(smooth.walls[0].normal, Vec3(0, 0, 1));
  EXPECT_EQ(smooth.walls[0].point.z(), 0.0);
  c.base = BaseType::rough;
  World w = make_world(build_spreading_scene(c));
  ASSERT_FALSE(w.rough.empty());
  EXPECT_NEAR(w.rough.ra, 3.1e-6, 0.3e-6);  // the paper's "about 3.2 um"
  EXPECT_NEAR(w.rough.top_z, 0.0, 0.0);
}

TEST(SpreadingCase, DepositedHeapHasNoOverlapsAndRestsInFrontOfTheBlade) {
  const SpreadingCase c = spreading_preset("smoke");
  const Scene s = build_spreading_scene(c);
  const SpreadingLayout l = spreading_layout(c);
  Particles p;
  for (const auto& q : s.particles) {
    add_sphere(p, q.id, q.position, Vec3::Zero(), Vec3::Zero(), q.radius, 2650.0, 0);
    EXPECT_GE(q.position.x() - q.radius, l.blade_start_x);
    EXPECT_GE(q.position.z() - q.radius, 0.0);
  }
  Box box;
  box.lower = s.domain.lower;
  box.upper = s.domain.upper;
  // No pair closer than touching (skin 0 would list touching pairs; use a tiny negative margin).
  EXPECT_TRUE(brute_force_pairs(p, box, -1e-9).empty());
  // A heap, not a layer: several particles high.
  double top = 0.0;
  for (const auto& q : s.particles) top = std::max(top, q.position.z());
  EXPECT_GT(top, 4 * 140e-6);
}

TEST(SpreadingCase, BadInputIsRefusedBeforeAnyWork) {
  SpreadingCase c = spreading_preset("quick");
  c.gap_height = 0.0;
  try {
    check_spreading_case(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gap_height"), std::string::npos);
  }
  c = spreading_preset("quick");
  c.base_length = 5e-3;
  try {
    check_spreading_case(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("beyond the base"), std::string::npos);
  }
  EXPECT_THROW(spreading_preset("huge"), ConfigError);
  // A gap below the largest diameter is physics, not an error.
  c = spreading_preset("quick");
  c.gap_height = 300e-6;
  const auto warnings = check_spreading_case(c);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("cannot pass"), std::string::npos);
  c.gap_height = 600e-6;
  EXPECT_TRUE(check_spreading_case(c).empty());
}

// The solver settings of a case reach its scene, and its text (so a resume with another step
// or skin is refused by the fingerprint); bad ones are refused naming the key.
TEST(SpreadingCase, TimeStepAndSkinReachTheScene) {
  SpreadingCase c = spreading_preset("smoke");
  c.time_step_fraction = 0.25;
  c.skin = 30e-6;
  const Scene s = build_spreading_scene(c);
  EXPECT_EQ(s.run.time_step_fraction, 0.25);
  EXPECT_EQ(s.run.skin, 30e-6);
  EXPECT_NE(s.source_text.find("time_step_fraction = 0.25"), std::string::npos);
  EXPECT_NE(s.source_text.find("skin = 3e-05"), std::string::npos);
  const Scene d = build_spreading_scene(spreading_preset("smoke"));
  EXPECT_EQ(d.run.skin, 0.0);  // automatic
  EXPECT_EQ(d.source_text.find("skin ="), std::string::npos);
  for (const auto& [key, bad] : std::vector<std::pair<std::string, double>>{{"time_step_fraction", 0.0}, {"time_step_fraction", 0.4}, {"skin", -1e-6}}) {
    SpreadingCase b = spreading_preset("smoke");
    (key == "skin" ? b.skin : b.time_step_fraction) = bad;
    try {
      check_spreading_case(b);
      FAIL() << key;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos);
    }
  }
}
