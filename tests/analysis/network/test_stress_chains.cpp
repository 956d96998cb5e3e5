// Stress-based force chains (Peters et al. 2005) on synthetic frames with
// known answers: the stress of one loaded particle against the formula, a
// straight loaded column (a chain, in any orientation), a zig-zag whose links
// lie 60 deg off the particles' principal directions (no chain; the same
// zig-zag at 30 deg is one), and isotropic random weak contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/network/contact_frame.hpp"
#include "analysis/network/stress_chains.hpp"

#include "tests/support/test_helpers.hpp"

namespace test_stress_chains {

using namespace jam::network;

constexpr double r0 = 100e-6;  // [m]
constexpr double F = 1e-3;     // [N]
constexpr double pi = std::numbers::pi;

using jam::testing::Rng;
using jam::testing::scale;
using jam::testing::unit;
double volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }

class FrameBuilder {
 public:
  void particle(std::int64_t id, const Vec3& x, double r = r0) {
    frame_.particles.push_back({id, x, r});
  }
  const Particle& get(std::int64_t id) const {
    return *std::find_if(frame_.particles.begin(), frame_.particles.end(),
                         [&](const Particle& p) { return p.id == id; });
  }
  // Compressive contact of |f| along the centre line; the contact point
  // divides the centre distance in the ratio of the radii.
  void pp(std::int64_t a, std::int64_t b, double f) {
    const Particle &pa = get(a), &pb = get(b);
    const Vec3 d = sub(pb.position, pa.position);
    const Vec3 n = unit(d);
    Contact c;
    c.id_a = a;
    c.id_b = b;
    c.normal_force = scale(n, -f);  // pushes a away from b
    c.point = add(pa.position, scale(d, pa.radius / (pa.radius + pb.radius)));
    frame_.contacts.push_back(c);
  }
  // A wall touching particle `id` on the side `dir` (unit) pushes it back.
  void wall(std::int64_t id, std::int64_t wall_id, const Vec3& dir, double f) {
    const Particle& p = get(id);
    Contact c;
    c.id_a = id;
    c.id_b = wall_id;
    c.normal_force = scale(dir, -f);
    c.point = add(p.position, scale(dir, p.radius));
    frame_.contacts.push_back(c);
  }
  ContactFrame& frame() { return frame_; }

 private:
  ContactFrame frame_;
};

// Weakly loaded pairs far from everything else, so that the mean of sigma_1
// has something to be above: `count` pairs along x, each squeezed between two
// side walls with `f`. Ids from 500.
void add_weak_pairs(FrameBuilder& fb, int count, double f) {
  for (int k = 0; k < count; ++k) {
    const std::int64_t a = 500 + 2 * k, b = a + 1;
    const Vec3 x{0.05 + 1e-3 * k, 0.0, 0.0};
    fb.particle(a, x);
    fb.particle(b, add(x, {2 * r0, 0.0, 0.0}));
    fb.pp(a, b, f);
    fb.wall(a, -3, {-1.0, 0.0, 0.0}, f);
    fb.wall(b, -4, {1.0, 0.0, 0.0}, f);
  }
}

const ParticleStress& stress_of(const StressChains& s, std::int64_t id) {
  return *std::find_if(s.particles.begin(), s.particles.end(),
                       [&](const ParticleStress& p) { return p.id == id; });
}

// ------------------------------------------------------------ stress

// One sphere squeezed between base and blade along z with F:
// sigma_zz = (1/V) * 2 F r = 3 F / (2 pi r^2), compressive positive, the rest 0.
TEST(ParticleStress, SqueezedSphereMatchesTheFormula) {
  FrameBuilder fb;
  fb.particle(1, {1e-3, 2e-3, r0});
  fb.wall(1, base_wall_id, {0.0, 0.0, -1.0}, F);
  fb.wall(1, blade_wall_id, {0.0, 0.0, 1.0}, F);
  fb.particle(2, {5e-3, 0.0, 0.0});  // no contact: not listed
  const std::vector<ParticleStress> s = particle_stresses(fb.frame());
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].id, 1);
  EXPECT_EQ(s[0].contact_count, 2u);
  const double expected = 3.0 * F / (2.0 * pi * r0 * r0);
  EXPECT_NEAR(s[0].tensor[8], expected, 1e-9 * expected);
  EXPECT_NEAR(s[0].major(), expected, 1e-9 * expected);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_NEAR(s[0].tensor[k], 0.0, 1e-12 * expected);
  EXPECT_NEAR(s[0].major_direction[2], 1.0, 1e-12);

  // Pulled instead of pushed (a stretched JKR neck): tension is negative.
  for (Contact& c : fb.frame().contacts) c.normal_force = scale(c.normal_force, -1.0);
  EXPECT_NEAR(particle_stresses(fb.frame())[0].principal[0], -expected, 1e-9 * expected);
}

// The particle on the far side of a contact feels the opposite force; a pair
// pressed together by walls has the same stress in both particles.
TEST(ParticleStress, BothSidesOfAContact) {
  FrameBuilder fb;
  fb.particle(1, {0.0, 0.0, 0.0});
  fb.particle(2, {0.0, 0.0, 2 * r0}, 2 * r0);  // larger: less stress
  fb.pp(1, 2, F);
  fb.wall(1, base_wall_id, {0.0, 0.0, -1.0}, F);
  fb.wall(2, blade_wall_id, {0.0, 0.0, 1.0}, F);
  // Radii 1 and 2 with centres 2 r0 apart: the point sits at 2/3 r0 and the
  // branch vectors are 2/3 r0 and 4/3 r0 long.
  const std::vector<ParticleStress> s = particle_stresses(fb.frame());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0].major(), F * (r0 + 2.0 / 3.0 * r0) / volume(r0), 1e-6);
  EXPECT_NEAR(s[1].major(), F * (2 * r0 + 4.0 / 3.0 * r0) / volume(2 * r0), 1e-6);
}

TEST(ParticleStress, PeriodicBranchVectorUsesTheMinimumImage) {
  FrameBuilder fb;
  fb.frame().period = {0.0, 3e-3, 0.0};
  fb.particle(1, {0.0, 3e-3 - 0.5 * r0, 0.0});  // contact point across the seam
  Contact c;
  c.id_a = 1;
  c.id_b = -3;
  c.point = {0.0, 0.5 * r0, 0.0};
  c.normal_force = {0.0, -F, 0.0};
  fb.frame().contacts.push_back(c);
  c.point = {0.0, 3e-3 - 1.5 * r0, 0.0};
  c.normal_force = {0.0, F, 0.0};
  fb.frame().contacts.push_back(c);
  const std::vector<ParticleStress> s = particle_stresses(fb.frame());
  EXPECT_NEAR(s[0].tensor[4], 2.0 * F * r0 / volume(r0), 1e-6);
}

TEST(ParticleStress, MissingParticleOrBadRadiusThrows) {
  FrameBuilder fb;
  fb.particle(1, {0.0, 0.0, 0.0}, 0.0);
  fb.wall(1, base_wall_id, {0.0, 0.0, -1.0}, F);
  EXPECT_THROW(particle_stresses(fb.frame()), std::invalid_argument);
  fb.frame().contacts.push_back({1, 7, {}, {}, {}, 0.0});
  EXPECT_THROW(particle_stresses(fb.frame()), std::out_of_range);
}

// ------------------------------------------------------------ chains

// Four spheres stacked along `axis`, squeezed end to end with F by two
// walls, each also touched lightly on its sides by a neighbour that a side
// wall holds (ids 101.., the background the column stands out from).
ContactFrame loaded_column(const Vec3& axis, const Vec3& side) {
  FrameBuilder fb;
  for (int k = 0; k < 4; ++k) fb.particle(1 + k, scale(axis, 2 * r0 * k));
  fb.wall(1, base_wall_id, scale(axis, -1.0), F);
  for (int k = 0; k < 3; ++k) fb.pp(1 + k, 2 + k, F);
  fb.wall(4, blade_wall_id, axis, F);
  for (int k = 0; k < 4; ++k) {
    for (int s : {-1, 1}) {
      const std::int64_t id = 100 + 2 * k + (s > 0 ? 1 : 0);
      fb.particle(id, add(scale(axis, 2 * r0 * k), scale(side, 2 * r0 * s)));
      fb.pp(id, 1 + k, 0.05 * F);
      fb.wall(id, -3, scale(side, s), 0.05 * F);
    }
  }
  return fb.frame();
}

TEST(StressChains, LoadedColumnOfFourIsOneChain) {
  const StressChains s = find_stress_chains(loaded_column({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}));
  ASSERT_EQ(s.chains.size(), 1u);
  const StressChain& c = s.chains[0];
  EXPECT_EQ(c.particle_ids, (std::vector<std::int64_t>{1, 2, 3, 4}));  // along -e1 -> +e1
  EXPECT_EQ(c.size(), 4u);
  EXPECT_NEAR(c.length, 6 * r0, 1e-15);
  // Each column sphere: axial 2 F r / V, lateral contacts add nothing along z.
  EXPECT_NEAR(c.mean_stress, 2 * F * r0 / volume(r0), 1e-6);
  EXPECT_NEAR(stress_of(s, 2).major_direction[2], 1.0, 1e-12);
  // The side spheres carry 1/20 of the load and stay below the mean.
  EXPECT_LT(stress_of(s, 100).major(), s.threshold);
  EXPECT_GT(stress_of(s, 1).major(), s.threshold);
}

// Objectivity: the same column along an arbitrary axis is the same chain.
TEST(StressChains, RotatedColumnIsStillOneChain) {
  const Vec3 axis = unit({1.0, 2.0, 3.0});
  const Vec3 side = unit({3.0, 0.0, -1.0});  // perpendicular to axis
  const StressChains s = find_stress_chains(loaded_column(axis, side));
  ASSERT_EQ(s.chains.size(), 1u);
  std::vector<std::int64_t> ids = s.chains[0].particle_ids;
  if (ids.front() > ids.back()) std::reverse(ids.begin(), ids.end());  // e1's sign is a convention
  EXPECT_EQ(ids, (std::vector<std::int64_t>{1, 2, 3, 4}));
  EXPECT_NEAR(std::abs(dot(stress_of(s, 3).major_direction, axis)), 1.0, 1e-9);
}

TEST(StressChains, ShorterThanMinLengthIsNoChain) {
  const ContactFrame frame = loaded_column({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0});
  StressChainParams p;
  p.min_length = 5;
  EXPECT_TRUE(find_stress_chains(frame, p).chains.empty());
}

// Five spheres in a zig-zag going up in z: link k leans theta from the
// vertical, alternately to +x and -x, with |f| = F. Walls press each sphere
// from below and above with F, which makes z its principal direction for
// theta = 60 (sigma_zz = 2F + 2F cos^2 60 = 2.5 F against sigma_xx = 1.5 F,
// in units of r / V), so every link is 60 deg off both principal directions.
ContactFrame zig_zag(double theta_deg) {
  FrameBuilder fb;
  const double t = theta_deg * pi / 180.0;
  Vec3 x{0.0, 0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    fb.particle(1 + k, x);
    const double s = k % 2 == 0 ? 1.0 : -1.0;
    x = add(x, {2 * r0 * s * std::sin(t), 0.0, 2 * r0 * std::cos(t)});
  }
  for (int k = 0; k < 4; ++k) fb.pp(1 + k, 2 + k, F);
  for (int k = 0; k < 5; ++k) {
    fb.wall(1 + k, -3, {0.0, 0.0, -1.0}, F);
    fb.wall(1 + k, -4, {0.0, 0.0, 1.0}, F);
  }
  // The ends get the missing link from a wall, so that every sphere is
  // loaded alike and has exactly z as its principal direction.
  fb.wall(1, -5, {std::sin(t), 0.0, -std::cos(t)}, F);
  fb.wall(5, -5, {std::sin(t), 0.0, std::cos(t)}, F);
  add_weak_pairs(fb, 10, 0.05 * F);
  return fb.frame();
}

TEST(StressChains, ZigZagAtSixtyDegreesIsBroken) {
  const StressChains s = find_stress_chains(zig_zag(60.0));
  for (std::int64_t id = 1; id <= 5; ++id) {
    const ParticleStress& p = stress_of(s, id);
    EXPECT_GT(p.major(), s.threshold) << id;  // highly stressed, yet
    EXPECT_NEAR(std::abs(p.major_direction[2]), 1.0, 1e-9) << id;
  }
  EXPECT_TRUE(s.chains.empty());  // no link is within 45 deg
}

// The same zig-zag at 30 deg: the links are within 45 deg, and it is a chain.
TEST(StressChains, ZigZagAtThirtyDegreesIsAChain) {
  const StressChains s = find_stress_chains(zig_zag(30.0));
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_EQ(s.chains[0].particle_ids, (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
  EXPECT_NEAR(s.chains[0].length, 8 * r0, 1e-15);
  // A stricter angle breaks it again.
  StressChainParams strict;
  strict.max_angle_deg = 25.0;
  EXPECT_TRUE(find_stress_chains(zig_zag(30.0), strict).chains.empty());
}

// A chain does not fold back: two links on the same side of a particle along
// its principal direction (a V) are not a chain through it.
TEST(StressChains, VShapeIsNotAChain) {
  FrameBuilder fb;
  const double t = 20.0 * pi / 180.0;
  fb.particle(1, {0.0, 0.0, 0.0});
  fb.particle(2, {2 * r0 * std::sin(t), 0.0, 2 * r0 * std::cos(t)});
  fb.particle(3, {-2 * r0 * std::sin(t), 0.0, 2 * r0 * std::cos(t)});
  fb.pp(1, 2, F);
  fb.pp(1, 3, F);
  fb.wall(1, base_wall_id, {0.0, 0.0, -1.0}, 2 * F * std::cos(t));
  fb.wall(2, blade_wall_id, {0.0, 0.0, 1.0}, F);
  fb.wall(3, blade_wall_id, {0.0, 0.0, 1.0}, F);
  add_weak_pairs(fb, 10, 0.05 * F);
  EXPECT_TRUE(find_stress_chains(fb.frame()).chains.empty());
}

// Isotropic random network: N spheres at random in a cube, each joined to its
// four nearest neighbours, compressive forces with the exponential
// distribution of granular packings and no preferred direction. Ids from
// `first_id`.
void add_isotropic(FrameBuilder& fb, std::uint32_t seed, int count, double f_mean,
                   std::int64_t first_id, const Vec3& origin) {
  Rng rng(seed);
  const double side = 2e-3;
  std::vector<std::int64_t> ids;
  for (int k = 0; k < count; ++k) {
    const std::int64_t id = first_id + k;
    fb.particle(id, add(origin, {rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side)}),
                rng.uniform(50e-6, 100e-6));
    ids.push_back(id);
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (std::int64_t a : ids) {
    std::vector<std::pair<double, std::int64_t>> near;
    for (std::int64_t b : ids)
      if (b != a) near.push_back({norm(sub(fb.get(a).position, fb.get(b).position)), b});
    std::partial_sort(near.begin(), near.begin() + 4, near.end());
    for (int k = 0; k < 4; ++k)
      pairs.push_back({std::min(a, near[k].second), std::max(a, near[k].second)});
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [a, b] : pairs) fb.pp(a, b, rng.exponential(f_mean));
}

TEST(StressChains, IsotropicRandomContactsGiveFewShortChains) {
  // The criterion is relative (above the mean), so an isotropic network has
  // highly stressed particles too (~36 % here), and by chance some of them
  // line up. Without spatial correlation each further link holds about
  // independently with some probability q, so chain lengths fall off
  // geometrically, ~q^L. Over 50 seeds of this network (400 spheres, 4
  // nearest neighbours, exponential forces) q ~ 0.2-0.25: ~9 % of the
  // spheres lie in chains, 79 % of the chains have exactly 3 spheres, the
  // longest has 8, no seed puts more than 14 % of its spheres in chains.
  // The bounds below hold for these 5 seeds with margin; a loaded column
  // puts all its spheres in one chain.
  std::vector<std::size_t> by_length(401, 0);
  std::size_t in_chains = 0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    FrameBuilder fb;
    add_isotropic(fb, seed, 400, 0.05 * F, 1000, {0.0, 0.0, 0.0});
    const StressChains s = find_stress_chains(fb.frame());
    std::size_t here = 0;
    for (const StressChain& c : s.chains) {
      ++by_length[c.size()];
      here += c.size();
      EXPECT_LE(c.size(), 8u) << "seed " << seed;
    }
    EXPECT_LT(static_cast<double>(here) / 400.0, 0.2) << "seed " << seed;
    in_chains += here;
  }
  EXPECT_LT(static_cast<double>(in_chains) / 2000.0, 0.15);
  std::size_t longer = 0;
  for (std::size_t k = 4; k < by_length.size(); ++k) longer += by_length[k];
  EXPECT_GT(by_length[3], 2 * longer);  // geometric fall-off
}

// A loaded column amid an isotropic network 10^4 times weaker: the column
// lifts the mean above the whole network and is the only chain.
TEST(StressChains, ColumnAmidIsotropicWeakNetwork) {
  FrameBuilder fb;
  const ContactFrame column = loaded_column({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0});
  for (const Particle& p : column.particles) fb.particle(p.id, p.position, p.radius);
  fb.frame().contacts = column.contacts;
  add_isotropic(fb, 7, 300, 1e-4 * F, 1000, {0.01, 0.0, 0.0});
  const StressChains s = find_stress_chains(fb.frame());
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_EQ(s.chains[0].particle_ids, (std::vector<std::int64_t>{1, 2, 3, 4}));
}

TEST(StressChains, ResultDoesNotDependOnInputOrder) {
  FrameBuilder fb;
  add_isotropic(fb, 3, 300, F, 1000, {0.0, 0.0, 0.0});
  const StressChains ref = find_stress_chains(fb.frame());
  ContactFrame shuffled = fb.frame();
  std::mt19937 gen(9);
  std::shuffle(shuffled.contacts.begin(), shuffled.contacts.end(), gen);
  std::shuffle(shuffled.particles.begin(), shuffled.particles.end(), gen);
  for (Contact& c : shuffled.contacts) {
    if (gen() % 2 == 0) continue;
    std::swap(c.id_a, c.id_b);
    c.normal_force = scale(c.normal_force, -1.0);
  }
  const StressChains s = find_stress_chains(shuffled);
  ASSERT_EQ(s.chains.size(), ref.chains.size());
  for (std::size_t k = 0; k < s.chains.size(); ++k)
    EXPECT_EQ(s.chains[k].particle_ids, ref.chains[k].particle_ids);
}

}  // namespace test_stress_chains
