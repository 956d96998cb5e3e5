// Contact records for the dump: ids, wall ids, force split, point, overlap.
#include <gtest/gtest.h>

#include "tests/support/scenes.hpp"
#include "sim/output/contact_records.hpp"
#include "sim/core/integrate.hpp"

using namespace jam;
using namespace jam::test;

TEST(ContactRecords, RestingPairOnTheBase) {
  Scene s = sand_scene(Vec3(0, 0, -1e-4), Vec3(1e-3, 1e-3, 1e-3));
  make_hertz(s);
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  const double r = 100e-6;
  add_particle(s, Vec3(0.5e-3, 0.5e-3, r), r);
  add_particle(s, Vec3(0.5e-3, 0.5e-3, 3 * r), r);
  s.particles[0].id = 10;
  s.particles[1].id = 11;
  World w = make_world(s);
  advance(w, static_cast<std::int64_t>(0.01 / w.dt));
  const auto all = collect_contacts(w);
  ASSERT_EQ(all.size(), 2u);  // the pair, then the lower sphere on the base
  const double mg = sphere_mass(r) * 9.81;
  const ContactRecord& pair = all[0];
  EXPECT_EQ(std::minmax(pair.id_a, pair.id_b), std::minmax<std::int64_t>(10, 11));
  // The upper sphere carries its weight on the lower one.
  EXPECT_NEAR(pair.normal_force.norm(), mg, 1e-3 * mg);
  EXPECT_NEAR(pair.tangential_force.norm(), 0.0, 1e-6 * mg);
  EXPECT_NEAR(pair.point.z(), 2 * r, 1e-6);
  EXPECT_GT(pair.overlap, 0.0);
  const ContactRecord& base = all[1];
  EXPECT_EQ(base.id_a, 10);
  EXPECT_EQ(base.id_b, -1);
  EXPECT_NEAR(base.normal_force.z(), 2 * mg, 1e-3 * mg);  // on the particle, up
  EXPECT_NEAR(base.point.z(), 0.0, 1e-15);
  EXPECT_NEAR(base.overlap, r - w.p.x[index_of(w, 10)].z(), 1e-15);
  // A region around the base contact keeps only it.
  const auto near_base = collect_contacts(w, XzRegion{0.0, 1e-3, -1e-5, 1e-5});
  ASSERT_EQ(near_base.size(), 1u);
  EXPECT_EQ(near_base[0].id_b, -1);
  EXPECT_EQ(wall_dump_id(w, 0), -1);
}
