// The funnel test's scene: its geometry holds the fill, the fill lies inside the
// closed funnel without overlaps, it stays there until the trapdoor drops and then
// runs out; bad inputs are named.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"
#include "sim/scene/funnel_case.hpp"
#include "sim/scene/scene_validate.hpp"
#include "sim/scene/walls.hpp"
#include "sim/schema/errors.hpp"

using namespace jam;

namespace test_funnel_case {

const WallSpec& wall_named(const Scene& s, const std::string& name) {
  for (const auto& w : s.walls)
    if (w.name == name) return w;
  throw std::runtime_error("no wall " + name);
}

std::string error_of(FunnelCase c) {
  try {
    build_funnel_scene(c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}


TEST(FunnelCase, TheFunnelHoldsTheFillAboveTheSteepestHeap) {
  const FunnelCase c = funnel_preset("funnel");
  const FunnelLayout l = funnel_layout(c);
  const Scene s = build_funnel_scene(c);
  EXPECT_EQ(s.particles.size(), 5000u);
  const WallSpec& f = wall_named(s, "funnel");
  EXPECT_EQ(f.kind, WallKind::cone);
  EXPECT_DOUBLE_EQ(f.lower_radius, 1.25e-3);
  EXPECT_NEAR(std::atan2(f.height, f.upper_radius - f.lower_radius) * 180.0 / std::numbers::pi, 60.0, 1e-9);
  // The funnel's volume is fill_margin times the bulk volume at a solid fraction of 0.55.
  double solid = 0.0;
  for (const auto& p : s.particles) solid += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius, 3);
  const double r0 = f.lower_radius, r1 = f.upper_radius;
  const double v = std::numbers::pi * f.height / 3.0 * (r0 * r0 + r0 * r1 + r1 * r1);
  EXPECT_NEAR(v, c.fill_margin * solid / 0.55, 1e-6 * v);
  // The outlet is above the apex of a 50 degree cone of the same bulk volume.
  const double r50 = std::cbrt(3.0 * solid / 0.55 / (std::numbers::pi * std::tan(50.0 * std::numbers::pi / 180.0)));
  EXPECT_GT(f.point.z(), r50 * std::tan(50.0 * std::numbers::pi / 180.0));
  // The base holds a 35 degree heap with room around it; the box is square.
  EXPECT_GE(l.box_width, 3.2 * l.expected_radius - 1e-12);
  EXPECT_DOUBLE_EQ(s.domain.upper.x(), s.domain.upper.y());
  // A heap of base radius about 20 D50 at 42 degrees: a slope of at least 15 D50 to fit.
  const double r42 = std::cbrt(3.0 * solid / 0.55 / (std::numbers::pi * std::tan(42.0 * std::numbers::pi / 180.0)));
  EXPECT_GT(r42 / l.d50, 18.0);
  EXPECT_NO_THROW(validate_scene(s));  // no overlaps, the cone clear of the periodic boundary
}

TEST(FunnelCase, TheFillLiesInsideTheClosedFunnel) {
  const Scene s = build_funnel_scene(funnel_preset("funnel"));
  const WallSpec& f = wall_named(s, "funnel");
  const WallSpec& g = wall_named(s, "gate");
  Wall cone;
  cone.kind = WallKind::cone;
  cone.point = f.point;
  cone.lower_radius = f.lower_radius;
  cone.upper_radius = f.upper_radius;
  cone.height = f.height;
  const double tan_b = f.height / (f.upper_radius - f.lower_radius);
  for (const auto& p : s.particles) {
    EXPECT_GE(p.position.z() - p.radius, g.upper.z() - 1e-12);  // on or above the trapdoor
    // Inside the funnel: the centre is on the inner side of the wall, a radius or more from it.
    const double rho = std::hypot(p.position.x() - f.point.x(), p.position.y() - f.point.y());
    const double z = std::min(p.position.z(), f.point.z() + f.height);
    EXPECT_LE(rho, f.lower_radius + (z - f.point.z()) / tan_b + 1e-12);
    EXPECT_GE(cone_hit(cone, p.position).dist, p.radius - 1e-9);
  }
  // The trapdoor covers the outlet and drops when the fill has settled.
  EXPECT_LE(g.lower.x(), f.point.x() - f.lower_radius);
  EXPECT_GE(g.upper.y(), f.point.y() + f.lower_radius);
  ASSERT_EQ(g.motion.segments.size(), 1u);
  EXPECT_DOUBLE_EQ(g.motion.segments[0].t_begin, funnel_preset("funnel").fill_time);
  EXPECT_LT(g.motion.segments[0].v_begin.z(), 0.0);
}

TEST(FunnelCase, TheFillStaysUntilTheTrapdoorDropsThenRunsOut) {
  FunnelCase c = funnel_preset("funnel-smoke");
  const Scene s = build_funnel_scene(c);
  const double outlet = wall_named(s, "funnel").point.z();
  World w = make_world(s);
  const auto below_outlet = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < w.p.size(); ++i) n += w.p.x[i].z() < outlet ? 1u : 0u;
    return n;
  };
  advance(w, static_cast<std::int64_t>(0.98 * c.fill_time / w.dt));
  EXPECT_EQ(below_outlet(), 0u) << "the closed funnel held its fill";
  EXPECT_EQ(w.p.size(), s.particles.size());
  // 20 ms after the drop, sand falls from the outlet (free fall alone needs sqrt(2 h / g)).
  advance(w, static_cast<std::int64_t>((0.02 + 0.02 * c.fill_time) / w.dt));
  EXPECT_GT(below_outlet(), s.particles.size() / 10);
}

TEST(FunnelCase, BadInputsAreNamed) {
  FunnelCase c = funnel_preset("funnel-smoke");
  c.outlet_diameter = 0.3e-3;
  EXPECT_NE(error_of(c).find("outlet_diameter: expected at least two largest diameters"), std::string::npos)
      << error_of(c);
  c = funnel_preset("funnel-smoke");
  c.wall_angle_deg = 95.0;
  EXPECT_NE(error_of(c).find("wall_angle_deg"), std::string::npos);
  c = funnel_preset("funnel-smoke");
  c.fill_time = c.max_time;
  EXPECT_NE(error_of(c).find("fill_time"), std::string::npos);
  c = funnel_preset("funnel-smoke");
  c.rest_quantile = 1.5;
  EXPECT_NE(error_of(c).find("rest_quantile"), std::string::npos);
  EXPECT_THROW(funnel_preset("hopper"), ConfigError);
}

}  // namespace test_funnel_case
