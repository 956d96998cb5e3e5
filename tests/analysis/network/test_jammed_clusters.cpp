// Jammed clusters on synthetic contact frames with a planted blade-base chain
// (the geometry of paper Fig. 7) amid a few hundred weakly loaded particles,
// strong force chains in the heap away from the blade edge, and strong
// clusters that touch only one wall. Chain ids, size ratio, d_max/gap, angle
// and persistence are known exactly and must come back so; the detector runs
// on its defaults unless a test says otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "analysis/network/contact_frame.hpp"
#include "analysis/network/jammed_clusters.hpp"

#include "tests/support/test_helpers.hpp"

namespace test_jammed_clusters {

using namespace jam::network;

constexpr double um = 1e-6;
constexpr double f_weak = 1e-4;   // [N] typical force of the weak background
constexpr double f_jam = 5e-3;    // [N] a jam: ~50x the background
constexpr double y_width = 3e-3;  // [m] periodic width, as in the paper

using jam::testing::Rng;
using jam::testing::scale;
using jam::testing::unit;

double angle_deg(const Vec3& from, const Vec3& to) {
  const Vec3 v = sub(to, from);
  return std::atan2(std::hypot(v[0], v[1]), v[2]) * 180.0 / std::numbers::pi;
}

class FrameBuilder {
 public:
  explicit FrameBuilder(double time = 0.0) {
    frame_.time = time;
    frame_.period = {0.0, y_width, 0.0};
  }

  void particle(std::int64_t id, const Vec3& x, double r) {
    frame_.particles.push_back({id, x, r});
  }

  const Particle& get(std::int64_t id) const {
    return *std::find_if(frame_.particles.begin(), frame_.particles.end(),
                         [&](const Particle& p) { return p.id == id; });
  }

  // A compressive contact of magnitude f along the centre line, with a small
  // tangential part so the total force is not purely normal.
  void pp(std::int64_t a, std::int64_t b, double f) {
    const Particle &pa = get(a), &pb = get(b);
    const Vec3 n = unit(sub(pa.position, pb.position));  // pushes a away from b
    const double ft = 0.1 * f;
    const double fn = std::sqrt(f * f - ft * ft);
    const Vec3 t = unit({-n[2], 0.0, n[0]});
    Contact c;
    c.id_a = a;
    c.id_b = b;
    c.normal_force = scale(n, fn);
    c.tangential_force = scale(t, ft);
    c.point = sub(pa.position, scale(n, pa.radius));
    c.overlap = 1e-7;
    frame_.contacts.push_back(c);
  }

  // A wall pushes particle `id` from `point` towards its centre with |f|.
  void wall(std::int64_t id, std::int64_t wall_id, const Vec3& point, double f) {
    Contact c;
    c.id_a = id;
    c.id_b = wall_id;
    c.normal_force = scale(unit(sub(get(id).position, point)), f);
    c.point = point;
    c.overlap = 1e-7;
    frame_.contacts.push_back(c);
  }

  ContactFrame& frame() { return frame_; }

 private:
  ContactFrame frame_;
};

// A 2 mm tall heap ahead of the blade and a thin layer behind it, N particles
// of 100-207 um (the paper's D10..D90) in random places, 40 % of them in the
// gap region around the blade edge, each joined to its
// three nearest neighbours with exponentially distributed forces of mean
// f_weak, and weak wall
// contacts (below any mean) for those near the base or the blade's bottom.
// Ids start at 1000 so the planted particles (< 1000) stand apart.
void add_background(FrameBuilder& fb, const GapGeometry& g, std::uint32_t seed, int count = 300) {
  Rng rng(seed);
  std::vector<std::int64_t> ids;
  const double x_rear = g.blade_front_x - g.blade_thickness;
  while (static_cast<int>(ids.size()) < count) {
    const double r = rng.uniform(50 * um, 103.5 * um);
    // Two in five crowd the gap around the blade edge, where jams form.
    const bool gap = rng.uniform() < 0.4;
    const Vec3 x =
        gap ? Vec3{rng.uniform(x_rear - 0.5e-3, g.blade_front_x + 1e-3), rng.uniform(0.0, y_width),
                   rng.uniform(r, g.blade_bottom_z + 200 * um)}
            : Vec3{rng.uniform(x_rear - 2e-3, g.blade_front_x + 4e-3), rng.uniform(0.0, y_width),
                   rng.uniform(r, 2e-3)};
    // Nothing inside the blade, and only a layer of one gap height behind it.
    if (x[0] < g.blade_front_x && x[2] + r > g.blade_bottom_z) continue;
    const std::int64_t id = 1000 + static_cast<std::int64_t>(ids.size());
    fb.particle(id, x, r);
    ids.push_back(id);
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (std::int64_t a : ids) {
    std::vector<std::pair<double, std::int64_t>> near;
    for (std::int64_t b : ids) {
      if (a == b) continue;
      Vec3 d = sub(fb.get(a).position, fb.get(b).position);
      d[1] -= y_width * std::round(d[1] / y_width);
      near.push_back({norm(d), b});
    }
    std::partial_sort(near.begin(), near.begin() + 3, near.end());
    for (int k = 0; k < 3; ++k)
      pairs.push_back({std::min(a, near[k].second), std::max(a, near[k].second)});
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [a, b] : pairs) fb.pp(a, b, rng.exponential(f_weak));
  for (std::int64_t id : ids) {
    const Particle& p = fb.get(id);
    if (p.position[2] < 300 * um) {
      fb.wall(id, base_wall_id, {p.position[0], p.position[1], g.base_z()},
              rng.uniform(0.05, 0.3) * f_weak);
    }
    if (p.position[0] < g.blade_front_x && p.position[0] > x_rear &&
        p.position[2] > g.blade_bottom_z - 250 * um) {
      fb.wall(id, blade_wall_id, {p.position[0], p.position[1], g.blade_bottom_z},
              rng.uniform(0.05, 0.3) * f_weak);
    }
  }
}

// The planted and decoy particles (ids < 1000) sit amid the background: each
// gets weak contacts with its two nearest background particles, some of them
// above the mean, so the strong clusters reach into the background.
void attach_to_background(FrameBuilder& fb, std::uint32_t seed) {
  Rng rng(seed);
  const std::vector<Particle> all = fb.frame().particles;
  for (const Particle& p : all) {
    if (p.id >= 1000) continue;
    std::vector<std::pair<double, std::int64_t>> near;
    for (const Particle& q : all) {
      if (q.id < 1000) continue;
      Vec3 d = sub(p.position, q.position);
      d[1] -= y_width * std::round(d[1] / y_width);
      near.push_back({norm(d), q.id});
    }
    std::partial_sort(near.begin(), near.begin() + 2, near.end());
    for (int k = 0; k < 2; ++k) fb.pp(p.id, near[k].second, rng.exponential(f_weak));
  }
}

// Strong contacts that are no jam: a force chain from the blade's front face
// 1.2 mm up through the heap to the base 1.5 mm ahead of the edge, a strong
// cluster on the base 3 mm ahead, a strong base-only pair in the layer behind
// the blade, and a particle pressed strongly against the blade's bottom face
// with nothing strong below it. Ids 900..
void add_decoys(FrameBuilder& fb, const GapGeometry& g) {
  const double fx = g.blade_front_x, y = 1.0e-3;
  const double r = 100 * um;
  // Heap chain, blade front face -> base.
  const Vec3 top{fx + r, y, 1.2e-3}, bottom{fx + 1.5e-3, y, r};
  for (int k = 0; k < 4; ++k) {
    const double s = k / 3.0;
    fb.particle(900 + k, add(top, scale(sub(bottom, top), s)), r);
  }
  fb.wall(900, blade_wall_id, {fx, y, 1.2e-3}, f_jam);
  for (int k = 0; k < 3; ++k) fb.pp(900 + k, 901 + k, f_jam);
  fb.wall(903, base_wall_id, {bottom[0], y, g.base_z()}, f_jam);
  // Far cluster on the base.
  fb.particle(910, {fx + 3.0e-3, y, r}, r);
  fb.particle(911, {fx + 3.0e-3 + 2 * r, y, r}, r);
  fb.particle(912, {fx + 3.0e-3 + r, y, r + std::sqrt(3.0) * r}, r);
  fb.pp(910, 911, 2 * f_jam);
  fb.pp(911, 912, 2 * f_jam);
  fb.pp(910, 912, 2 * f_jam);
  fb.wall(910, base_wall_id, {fx + 3.0e-3, y, g.base_z()}, 2 * f_jam);
  fb.wall(911, base_wall_id, {fx + 3.0e-3 + 2 * r, y, g.base_z()}, 2 * f_jam);
  // Base-only pair in the layer just behind the blade (inside the region).
  const double xb = fx - g.blade_thickness - 100 * um;
  fb.particle(920, {xb, 2.0e-3, r}, r);
  fb.particle(921, {xb + 2 * r, 2.0e-3, r}, r);
  fb.pp(920, 921, f_jam);
  fb.wall(920, base_wall_id, {xb, 2.0e-3, g.base_z()}, f_jam);
  // Pressed against the bottom face, weak below.
  fb.particle(930, {fx - 300 * um, 2.5e-3, g.blade_bottom_z - r}, r);
  fb.wall(930, blade_wall_id, {fx - 300 * um, 2.5e-3, g.blade_bottom_z}, f_jam);
}

struct Planted {
  std::vector<std::int64_t> ids;  // blade side first
  std::vector<double> diameters;
  Vec3 blade_point{}, base_point{};
};

// Two particles, paper Fig. 7(a,c,d): the large one (id_large, d_large) rests
// against the blade's bottom front corner, the small one is wedged between it
// and the base at `phi` from straight below the large one's centre (positive
// towards +x); its rolling around the large one is a change of phi.
Planted plant_pair(FrameBuilder& fb, const GapGeometry& g, std::int64_t id_large, double d_large,
                   std::int64_t id_small, double d_small, double phi_deg, double force,
                   double y = 1.5e-3) {
  const double rl = 0.5 * d_large, rs = 0.5 * d_small;
  const double phi = phi_deg * std::numbers::pi / 180.0;
  const double zl = g.base_z() + rs + (rl + rs) * std::cos(phi);
  const double dz = g.blade_bottom_z - zl;  // corner above the large centre
  const double xl = g.blade_front_x + std::sqrt(rl * rl - dz * dz);
  const Vec3 large{xl, y, zl};
  const Vec3 small{xl + (rl + rs) * std::sin(phi), y, g.base_z() + rs};
  fb.particle(id_large, large, rl);
  fb.particle(id_small, small, rs);
  Planted p{{id_large, id_small},
            {d_large, d_small},
            {g.blade_front_x, y, g.blade_bottom_z},
            {small[0], y, g.base_z()}};
  fb.wall(id_large, blade_wall_id, p.blade_point, force);
  fb.pp(id_large, id_small, 0.9 * force);
  fb.wall(id_small, base_wall_id, p.base_point, 1.1 * force);
  return p;
}

// Three particles under the blade's bottom face, paper Fig. 7(b): diameters
// top to bottom, the links leaning theta1 (top-middle) and theta2
// (middle-bottom) from the vertical, theta2 solved so the top particle
// touches the bottom face.
Planted plant_triple(FrameBuilder& fb, const GapGeometry& g, const std::vector<std::int64_t>& ids,
                     const std::vector<double>& d, double theta2_deg, double force) {
  const double r0 = 0.5 * d[0], r1 = 0.5 * d[1], r2 = 0.5 * d[2];
  const double t2 = theta2_deg * std::numbers::pi / 180.0;
  const double y = 0.7e-3;
  const Vec3 bottom{g.blade_front_x - 400 * um, y, g.base_z() + r2};
  const Vec3 middle = add(bottom, {(r1 + r2) * std::sin(t2), 0.0, (r1 + r2) * std::cos(t2)});
  const double rise = g.blade_bottom_z - r0 - middle[2];
  const double t1 = -std::acos(rise / (r0 + r1));  // leans back towards -x
  const Vec3 top = add(middle, {(r0 + r1) * std::sin(t1), 0.0, (r0 + r1) * std::cos(t1)});
  fb.particle(ids[0], top, r0);
  fb.particle(ids[1], middle, r1);
  fb.particle(ids[2], bottom, r2);
  Planted p{ids, d, {top[0], y, g.blade_bottom_z}, {bottom[0], y, g.base_z()}};
  fb.wall(ids[0], blade_wall_id, p.blade_point, force);
  fb.pp(ids[0], ids[1], force);
  fb.pp(ids[1], ids[2], 1.2 * force);
  fb.wall(ids[2], base_wall_id, p.base_point, 1.3 * force);
  return p;
}

GapGeometry gap400() { return {400 * um, 5e-3, 400 * um, 1e-3}; }

void expect_chain(const JammedCluster& c, const Planted& p, double gap) {
  EXPECT_EQ(c.particle_ids, p.ids);
  ASSERT_EQ(c.diameters.size(), p.diameters.size());
  for (std::size_t k = 0; k < p.diameters.size(); ++k)
    EXPECT_DOUBLE_EQ(c.diameters[k], p.diameters[k]);
  const auto [lo, hi] = std::minmax_element(p.diameters.begin(), p.diameters.end());
  EXPECT_DOUBLE_EQ(c.size_ratio, *hi / *lo);
  EXPECT_DOUBLE_EQ(c.largest_to_gap, *hi / gap);
  EXPECT_NEAR(c.angle_from_vertical_deg, angle_deg(p.base_point, p.blade_point), 1e-9);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(c.blade_point[k], p.blade_point[k]);
    EXPECT_DOUBLE_EQ(c.base_point[k], p.base_point[k]);
  }
}

// ------------------------------------------------------------ single frames

TEST(JammedClusters, TwoParticleChainOfFig7aAmidBackground) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  add_background(fb, g, 1);
  add_decoys(fb, g);
  const Planted p = plant_pair(fb, g, 7, 320 * um, 8, 246 * um, -20.0, f_jam);
  attach_to_background(fb, 11);
  // A second, weaker route into the same cluster: blade -> 950 -> 7 -> 8 -> base.
  const Particle& large = fb.get(7);
  fb.particle(950, {large.position[0] - 200 * um, 1.5e-3, g.blade_bottom_z - 100 * um}, 100 * um);
  fb.wall(950, blade_wall_id, {large.position[0] - 200 * um, 1.5e-3, g.blade_bottom_z}, 5 * f_weak);
  fb.pp(950, 7, 5 * f_weak);

  const FrameJams r = find_jammed_clusters(fb.frame(), g);
  ASSERT_EQ(r.clusters.size(), 1u);
  const JammedCluster& c = r.clusters[0];
  expect_chain(c, p, g.gap_height);
  EXPECT_NEAR(c.size_ratio, 1.3, 0.01);  // the paper's numbers
  EXPECT_DOUBLE_EQ(c.largest_to_gap, 0.8);
  EXPECT_LT(c.angle_from_vertical_deg, 20.0);  // near vertical, as in Fig. 7(a)
  EXPECT_DOUBLE_EQ(c.max_contact_force, 1.1 * f_jam);
  EXPECT_DOUBLE_EQ(c.min_contact_force, 0.9 * f_jam);
  EXPECT_FALSE(c.persistent);  // one frame cannot tell
  EXPECT_TRUE(std::is_sorted(c.cluster_ids.begin(), c.cluster_ids.end()));
  EXPECT_TRUE(std::binary_search(c.cluster_ids.begin(), c.cluster_ids.end(), 7));
  // The weaker route through 950 and the above-mean background contacts are
  // part of the cluster, not of the chain.
  EXPECT_TRUE(std::binary_search(c.cluster_ids.begin(), c.cluster_ids.end(), 950));
  EXPECT_GT(c.cluster_ids.size(), 3u);
  EXPECT_GE(c.cluster_ids.back(), 1000);

  // The threshold is the mean particle-particle force: the background's
  // f_weak lifted by the few strong contacts (decoys and jam), still far
  // below the jam's forces.
  EXPECT_GT(r.settings.mean_contact_force, f_weak);
  EXPECT_LT(r.settings.mean_contact_force, 3.0 * f_weak);
  EXPECT_DOUBLE_EQ(r.settings.strong_threshold, r.settings.mean_contact_force);
  EXPECT_DOUBLE_EQ(r.settings.length_scale, 320 * um);
}

TEST(JammedClusters, ThreeParticleChainOfFig7bUnderTheBottomFace) {
  const GapGeometry g{500 * um, 8e-3, 500 * um, 1e-3};
  FrameBuilder fb;
  add_background(fb, g, 2);
  add_decoys(fb, g);
  const Planted p = plant_triple(fb, g, {31, 12, 45}, {400 * um, 300 * um, 250 * um}, 72.5, f_jam);
  attach_to_background(fb, 12);

  const FrameJams r = find_jammed_clusters(fb.frame(), g);
  ASSERT_EQ(r.clusters.size(), 1u);
  expect_chain(r.clusters[0], p, g.gap_height);
  EXPECT_DOUBLE_EQ(r.clusters[0].size_ratio, 1.6);
  EXPECT_DOUBLE_EQ(r.clusters[0].largest_to_gap, 0.8);
  EXPECT_LT(r.clusters[0].angle_from_vertical_deg, 15.0);  // the zig-zag nets out near vertical
  EXPECT_DOUBLE_EQ(r.clusters[0].max_contact_force, 1.3 * f_jam);
}

TEST(JammedClusters, NoBladeBaseChainNoCluster) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  add_background(fb, g, 3);
  add_decoys(fb, g);
  attach_to_background(fb, 13);
  const FrameJams r = find_jammed_clusters(fb.frame(), g);
  EXPECT_TRUE(r.clusters.empty());
}

TEST(JammedClusters, WeakBladeContactIsNoJam) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  add_background(fb, g, 4);
  plant_pair(fb, g, 7, 320 * um, 8, 246 * um, 0.0, f_jam);
  fb.frame().contacts[fb.frame().contacts.size() - 3].normal_force = {0.0, 0.0, -0.1 * f_weak};
  EXPECT_TRUE(find_jammed_clusters(fb.frame(), g).clusters.empty());
}

TEST(JammedClusters, RegionIsWhatKeepsTheHeapChainOut) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  add_background(fb, g, 5);
  add_decoys(fb, g);
  attach_to_background(fb, 15);
  JamClusterParams wide;
  wide.x_margin = 100.0;  // 32 mm
  wide.z_margin = 100.0;
  const FrameJams r = find_jammed_clusters(fb.frame(), g, wide);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].particle_ids, (std::vector<std::int64_t>{900, 901, 902, 903}));
  EXPECT_GT(r.clusters[0].angle_from_vertical_deg, 45.0);  // a heap chain leans
}

TEST(JammedClusters, SingleParticleTouchingBothIsAClusterOfOne) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  fb.particle(1, {g.blade_front_x - 100 * um, 0.0, 200 * um}, 200 * um);
  fb.particle(2, {g.blade_front_x + 1e-3, 0.0, 100 * um}, 100 * um);
  fb.pp(1, 2, f_weak);  // sets the mean
  fb.wall(1, blade_wall_id, {g.blade_front_x - 100 * um, 0.0, 400 * um}, f_jam);
  fb.wall(1, base_wall_id, {g.blade_front_x - 100 * um, 0.0, 0.0}, f_jam);
  const FrameJams r = find_jammed_clusters(fb.frame(), g);
  ASSERT_EQ(r.clusters.size(), 1u);
  EXPECT_EQ(r.clusters[0].particle_ids, (std::vector<std::int64_t>{1}));
  EXPECT_DOUBLE_EQ(r.clusters[0].size_ratio, 1.0);
  EXPECT_DOUBLE_EQ(r.clusters[0].largest_to_gap, 1.0);
  EXPECT_DOUBLE_EQ(r.clusters[0].angle_from_vertical_deg, 0.0);
}

// Two blade -> base routes in one cluster: the widest wins even when longer,
// and of two equally wide the shorter, then the smaller ids.
TEST(JammedClusters, WidestPathThenFewestParticlesThenSmallestIds) {
  const GapGeometry g = gap400();
  const auto build = [&](double f_short) {
    FrameBuilder fb;
    const double r = 100 * um, fx = g.blade_front_x;
    // Long route 1-2-3, short route 5-6 beside it; 2 and 5 touch.
    fb.particle(1, {fx - 100 * um, 0.0, 300 * um}, r);
    fb.particle(2, {fx - 100 * um + 2 * r * std::sin(0.5), 0.0, 300 * um - 2 * r * std::cos(0.5)},
                r);
    fb.particle(3, {fx - 100 * um, 0.0, 100 * um}, r);
    fb.particle(5, {fx + 150 * um, 0.0, 300 * um}, r);
    fb.particle(6, {fx + 150 * um, 0.0, 100 * um}, r);
    fb.wall(1, blade_wall_id, {fx - 100 * um, 0.0, 400 * um}, 3 * f_jam);
    fb.pp(1, 2, 3 * f_jam);
    fb.pp(2, 3, 3 * f_jam);
    fb.wall(3, base_wall_id, {fx - 100 * um, 0.0, 0.0}, 3 * f_jam);
    fb.wall(5, blade_wall_id, {fx, 0.0, 400 * um}, f_short);
    fb.pp(5, 6, f_short);
    fb.wall(6, base_wall_id, {fx + 150 * um, 0.0, 0.0}, f_short);
    fb.pp(2, 5, 2 * f_jam);
    JamClusterParams params;
    params.strong_force = f_weak;
    return find_jammed_clusters(fb.frame(), g, params);
  };
  const FrameJams wide = build(2 * f_jam);
  ASSERT_EQ(wide.clusters.size(), 1u);
  EXPECT_EQ(wide.clusters[0].particle_ids, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(wide.clusters[0].cluster_ids, (std::vector<std::int64_t>{1, 2, 3, 5, 6}));
  EXPECT_DOUBLE_EQ(wide.clusters[0].min_contact_force, 3 * f_jam);
  const FrameJams tie = build(3 * f_jam);
  ASSERT_EQ(tie.clusters.size(), 1u);
  EXPECT_EQ(tie.clusters[0].particle_ids, (std::vector<std::int64_t>{5, 6}));
}

TEST(JammedClusters, ResultDoesNotDependOnInputOrderOrPairOrientation) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  add_background(fb, g, 6);
  add_decoys(fb, g);
  plant_pair(fb, g, 7, 320 * um, 8, 246 * um, -15.0, f_jam);
  attach_to_background(fb, 16);
  const FrameJams ref = find_jammed_clusters(fb.frame(), g);

  ContactFrame shuffled = fb.frame();
  std::mt19937 gen(42);
  std::shuffle(shuffled.contacts.begin(), shuffled.contacts.end(), gen);
  std::shuffle(shuffled.particles.begin(), shuffled.particles.end(), gen);
  for (Contact& c : shuffled.contacts) {  // the same contact seen from its other side
    if (c.with_wall() || gen() % 2 == 0) continue;
    std::swap(c.id_a, c.id_b);
    c.normal_force = scale(c.normal_force, -1.0);
    c.tangential_force = scale(c.tangential_force, -1.0);
  }
  const FrameJams r = find_jammed_clusters(shuffled, g);
  ASSERT_EQ(r.clusters.size(), ref.clusters.size());
  for (std::size_t k = 0; k < r.clusters.size(); ++k) {
    EXPECT_EQ(r.clusters[k].particle_ids, ref.clusters[k].particle_ids);
    EXPECT_EQ(r.clusters[k].cluster_ids, ref.clusters[k].cluster_ids);
    EXPECT_DOUBLE_EQ(r.clusters[k].angle_from_vertical_deg,
                     ref.clusters[k].angle_from_vertical_deg);
  }
}

TEST(JammedClusters, AbsoluteThresholdOverridesTheMean) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  add_background(fb, g, 7);
  plant_pair(fb, g, 7, 320 * um, 8, 246 * um, 10.0, f_jam);
  JamClusterParams params;
  params.strong_force = 0.95 * f_jam;  // above the 0.9 f_jam link
  const FrameJams r = find_jammed_clusters(fb.frame(), g, params);
  EXPECT_DOUBLE_EQ(r.settings.strong_threshold, 0.95 * f_jam);
  EXPECT_TRUE(r.clusters.empty());
  params.strong_force = 0.85 * f_jam;
  EXPECT_EQ(find_jammed_clusters(fb.frame(), g, params).clusters.size(), 1u);
}

TEST(JammedClusters, BadInputThrows) {
  const GapGeometry g = gap400();
  FrameBuilder fb;
  fb.particle(1, {0.0, 0.0, 0.0}, 1e-4);
  fb.wall(1, base_wall_id, {0.0, 0.0, -1e-4}, 1.0);
  fb.frame().contacts.push_back({2, 1, {}, {}, {}, 0.0});  // particle 2 is not in the table
  EXPECT_THROW(find_jammed_clusters(fb.frame(), g), std::out_of_range);
  fb.frame().particles.push_back({1, {}, 1e-4});
  EXPECT_THROW(find_jammed_clusters(fb.frame(), g), std::invalid_argument);  // id twice
  EXPECT_THROW(find_jammed_clusters(ContactFrame{}, GapGeometry{0.0, 0.0, 0.0, 0.0}),
               std::invalid_argument);
  EXPECT_TRUE(find_jammed_clusters(ContactFrame{}, g).clusters.empty());
}

TEST(JammedClusters, Jaccard) {
  EXPECT_DOUBLE_EQ(jaccard({1, 2}, {2, 1}), 1.0);
  EXPECT_DOUBLE_EQ(jaccard({1, 2}, {1, 3}), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(jaccard({1, 2}, {1, 2, 3}), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(jaccard({1, 2}, {3, 4}), 0.0);
  EXPECT_DOUBLE_EQ(jaccard({}, {}), 1.0);
}

// ------------------------------------------------------------ events

constexpr double blade_speed = 0.08;  // [m/s] the paper's U
constexpr double frame_dt = 1e-3;     // [s]

struct Event {
  std::vector<ContactFrame> frames;
  std::vector<GapGeometry> geometry;
  std::vector<Planted> planted;  // per frame; empty ids = no jam in that frame
};

// Frame k of an event: the blade has moved on, the background is new.
FrameBuilder event_frame(Event& e, int k, GapGeometry& g) {
  g = gap400();
  g.blade_front_x += blade_speed * frame_dt * k;
  FrameBuilder fb(0.3 + frame_dt * k);
  add_background(fb, g, 100 + static_cast<std::uint32_t>(k));
  add_decoys(fb, g);
  e.geometry.push_back(g);
  return fb;
}

// Long jam of Fig. 7(c,d): size ratio 2, the large particle held at the
// blade edge while the small one rolls from -30 to +30 deg around it; the
// force peaks mid-event.
Event long_jam(int frames, const std::vector<bool>& jammed = {}) {
  Event e;
  for (int k = 0; k < frames; ++k) {
    GapGeometry g;
    FrameBuilder fb = event_frame(e, k, g);
    const bool on = jammed.empty() || jammed[static_cast<std::size_t>(k)];
    const double phi = -30.0 + 60.0 * k / (frames - 1);
    const double force = f_jam * (1.0 + 0.5 * std::sin(std::numbers::pi * k / (frames - 1)));
    e.planted.push_back(on ? plant_pair(fb, g, 7, 320 * um, 8, 160 * um, phi, force) : Planted{});
    attach_to_background(fb, 200 + static_cast<std::uint32_t>(k));
    e.frames.push_back(std::move(fb.frame()));
  }
  return e;
}

TEST(JammedEvents, LongJamSameParticlesSmallOneRollsAround) {
  const Event e = long_jam(7);
  const EventJams r = find_event_clusters(e.frames, e.geometry);
  ASSERT_EQ(r.frames.size(), 7u);
  for (std::size_t k = 0; k < 7; ++k) {
    ASSERT_EQ(r.frames[k].clusters.size(), 1u) << "frame " << k;
    expect_chain(r.frames[k].clusters[0], e.planted[k], 400 * um);
  }
  // The rolling shows in the angle, which sweeps across the vertical.
  EXPECT_GT(std::abs(r.frames[0].clusters[0].angle_from_vertical_deg -
                     r.frames[6].clusters[0].angle_from_vertical_deg),
            5.0);

  ASSERT_EQ(r.clusters.size(), 1u);
  const JammedCluster& c = r.clusters[0];
  EXPECT_TRUE(c.persistent);
  EXPECT_EQ(c.frames_jammed, 7u);
  EXPECT_EQ(c.event_frames, 7u);
  EXPECT_DOUBLE_EQ(c.size_ratio, 2.0);
  EXPECT_DOUBLE_EQ(c.largest_to_gap, 0.8);
  // The event reports the strongest sighting: mid-event, frame 3.
  expect_chain(c, e.planted[3], 400 * um);
  EXPECT_DOUBLE_EQ(c.time, e.frames[3].time);
  EXPECT_DOUBLE_EQ(c.max_contact_force, 1.1 * 1.5 * f_jam);
}

TEST(JammedEvents, PersistenceNeedsEightyPercentOfFrames) {
  const Event four_of_five = long_jam(5, {true, true, false, true, true});
  const EventJams a = find_event_clusters(four_of_five.frames, four_of_five.geometry);
  ASSERT_EQ(a.clusters.size(), 1u);
  EXPECT_EQ(a.clusters[0].frames_jammed, 4u);
  EXPECT_TRUE(a.clusters[0].persistent);

  const Event three_of_five = long_jam(5, {true, false, true, false, true});
  const EventJams b = find_event_clusters(three_of_five.frames, three_of_five.geometry);
  ASSERT_EQ(b.clusters.size(), 1u);
  EXPECT_EQ(b.clusters[0].frames_jammed, 3u);
  EXPECT_FALSE(b.clusters[0].persistent);
}

TEST(JammedEvents, JammedPairChangesNotPersistent) {
  Event e;
  for (int k = 0; k < 6; ++k) {
    GapGeometry g;
    FrameBuilder fb = event_frame(e, k, g);
    if (k < 3) {
      plant_pair(fb, g, 7, 320 * um, 8, 246 * um, 10.0, f_jam);
    } else {
      plant_pair(fb, g, 17, 300 * um, 18, 200 * um, -10.0, f_jam);
    }
    attach_to_background(fb, 300 + static_cast<std::uint32_t>(k));
    e.frames.push_back(std::move(fb.frame()));
  }
  const EventJams r = find_event_clusters(e.frames, e.geometry);
  ASSERT_EQ(r.clusters.size(), 2u);
  EXPECT_EQ(r.clusters[0].particle_ids, (std::vector<std::int64_t>{7, 8}));
  EXPECT_EQ(r.clusters[1].particle_ids, (std::vector<std::int64_t>{17, 18}));
  for (const JammedCluster& c : r.clusters) {
    EXPECT_FALSE(c.persistent);
    EXPECT_EQ(c.frames_jammed, 3u);
  }
}

// Replacing the small particle is a new jam too ({7,8} vs {7,9}: Jaccard 1/3).
TEST(JammedEvents, SmallParticleReplacedNotPersistent) {
  Event e;
  for (int k = 0; k < 6; ++k) {
    GapGeometry g;
    FrameBuilder fb = event_frame(e, k, g);
    plant_pair(fb, g, 7, 320 * um, k < 3 ? 8 : 9, 160 * um, 0.0, f_jam);
    attach_to_background(fb, 400 + static_cast<std::uint32_t>(k));
    e.frames.push_back(std::move(fb.frame()));
  }
  const EventJams r = find_event_clusters(e.frames, e.geometry);
  ASSERT_EQ(r.clusters.size(), 2u);
  EXPECT_FALSE(r.clusters[0].persistent);
  EXPECT_FALSE(r.clusters[1].persistent);
}

TEST(JammedEvents, SingleFrameEventIsNotPersistent) {
  const Event e = long_jam(2);
  const EventJams two = find_event_clusters(e.frames, e.geometry);
  ASSERT_EQ(two.clusters.size(), 1u);
  EXPECT_TRUE(two.clusters[0].persistent);
  const EventJams one =
      find_event_clusters(std::span(e.frames).first(1), std::span(e.geometry).first(1));
  ASSERT_EQ(one.clusters.size(), 1u);
  EXPECT_FALSE(one.clusters[0].persistent);
  EXPECT_THROW(find_event_clusters(e.frames, std::span(e.geometry).first(1)),
               std::invalid_argument);
}

// The primary chain of an event is the one whose weakest link carried the
// most, not the first seen nor the one with the strongest single contact:
// amid a dense background and the heap's decoys, a triple with one very
// strong contact (8 f_jam) but a 1.5 f_jam bottleneck is seen from the first
// frame, a four-particle column with a 1.7 f_jam bottleneck from the second,
// and the planted pair (bottleneck 0.9 x 2 f_jam) only from the third.
TEST(JammedEvents, PrimaryChainFirstAmidStrongDecoyChains) {
  Event e;
  for (int k = 0; k < 6; ++k) {
    GapGeometry g;
    FrameBuilder fb = event_frame(e, k, g);
    plant_triple(fb, g, {20, 21, 22}, {200 * um, 150 * um, 100 * um}, 10.0, 1.5 * f_jam);
    for (Contact& c : fb.frame().contacts)
      if (c.id_a == 20 && c.id_b == blade_wall_id) c.normal_force = scale(c.normal_force, 8.0 / 1.5);
    if (k >= 1) {
      const double x = g.blade_front_x - 300 * um, y = 2.4e-3;
      for (int i = 0; i < 4; ++i) fb.particle(30 + i, {x, y, g.blade_bottom_z - (50 + 100 * i) * um}, 50 * um);
      fb.wall(30, blade_wall_id, {x, y, g.blade_bottom_z}, 3 * f_jam);
      fb.pp(30, 31, 3 * f_jam);
      fb.pp(31, 32, 1.7 * f_jam);
      fb.pp(32, 33, 3 * f_jam);
      fb.wall(33, base_wall_id, {x, y, g.base_z()}, 3 * f_jam);
    }
    if (k >= 2) plant_pair(fb, g, 7, 320 * um, 8, 160 * um, 5.0, 2 * f_jam);
    attach_to_background(fb, 500 + static_cast<std::uint32_t>(k));
    e.frames.push_back(std::move(fb.frame()));
  }
  const EventJams r = find_event_clusters(e.frames, e.geometry);
  ASSERT_EQ(r.clusters.size(), 3u);
  EXPECT_EQ(r.clusters[0].particle_ids, (std::vector<std::int64_t>{7, 8}));
  EXPECT_NEAR(r.clusters[0].min_contact_force, 1.8 * f_jam, 1e-12);
  EXPECT_DOUBLE_EQ(r.clusters[0].time, e.frames[2].time);  // equal sightings: the earliest
  EXPECT_EQ(r.clusters[1].particle_ids, (std::vector<std::int64_t>{30, 31, 32, 33}));
  EXPECT_NEAR(r.clusters[1].min_contact_force, 1.7 * f_jam, 1e-12);
  EXPECT_EQ(r.clusters[2].particle_ids, (std::vector<std::int64_t>{20, 21, 22}));
  EXPECT_NEAR(r.clusters[2].max_contact_force, 8 * f_jam, 1e-12);  // the strongest contact is not what ranks
  for (std::size_t k = 1; k < r.clusters.size(); ++k)
    EXPECT_TRUE(primary_first(r.clusters[k - 1], r.clusters[k]));
  // Every frame ranks its own chains the same way.
  for (std::size_t k = 2; k < r.frames.size(); ++k) {
    ASSERT_FALSE(r.frames[k].clusters.empty());
    EXPECT_EQ(r.frames[k].clusters[0].particle_ids, (std::vector<std::int64_t>{7, 8})) << "frame " << k;
  }
}

// Ties in the bottleneck go to the chain of fewer particles, then the smaller ids.
TEST(JammedEvents, PrimaryFirstOrdersTiesByLength) {
  JammedCluster a, b, c;
  a.min_contact_force = b.min_contact_force = c.min_contact_force = 1.0;
  a.particle_ids = {5, 6, 7};
  b.particle_ids = {9, 10};
  c.particle_ids = {3, 4};
  EXPECT_TRUE(primary_first(b, a));
  EXPECT_TRUE(primary_first(c, b));
  EXPECT_FALSE(primary_first(a, c));
  c.min_contact_force = 0.5;
  EXPECT_TRUE(primary_first(a, c));
}


// What analyse does with a long event of a big dump: each frame searched on its own as it
// is read, then grouped. The result must be the one of the whole event at once.
TEST(JammedEvents, StreamedFramesGroupLikeTheWholeEvent) {
  const Event e = long_jam(5, {true, true, false, true, true});
  const EventJams whole = find_event_clusters(e.frames, e.geometry);
  std::vector<FrameJams> one_by_one;
  for (std::size_t k = 0; k < e.frames.size(); ++k) one_by_one.push_back(find_jammed_clusters(e.frames[k], e.geometry[k]));
  const EventJams streamed = group_event_clusters(std::move(one_by_one));
  ASSERT_EQ(streamed.frames.size(), whole.frames.size());
  ASSERT_EQ(streamed.clusters.size(), whole.clusters.size());
  ASSERT_EQ(whole.clusters.size(), 1u);
  for (std::size_t i = 0; i < whole.clusters.size(); ++i) {
    EXPECT_EQ(streamed.clusters[i].particle_ids, whole.clusters[i].particle_ids);
    EXPECT_EQ(streamed.clusters[i].time, whole.clusters[i].time);
    EXPECT_EQ(streamed.clusters[i].frames_jammed, 4u);
    EXPECT_EQ(streamed.clusters[i].event_frames, 5u);
    EXPECT_EQ(streamed.clusters[i].persistent, whole.clusters[i].persistent);
  }
  JamClusterParams bad;
  bad.min_jaccard = 0.0;
  EXPECT_THROW(group_event_clusters({}, bad), std::invalid_argument);
}

TEST(JamFormation, FirstAndLastSightingsBracketWhenAChainFormedAndBroke) {
  // Frames every 20 us (captured) from 1.000 to 1.180 ms; chain A is seen from the 3rd to the
  // 7th frame, chain B only in the last. A formed after 1.020 and by 1.040 ms, broke after
  // 1.120 and by 1.140 ms: its lifetime lies in [80, 120] us. B has no frame after it.
  const auto chain = [](std::vector<std::int64_t> ids, double bottleneck) {
    JammedCluster c;
    c.particle_ids = ids;
    c.min_contact_force = bottleneck;
    return c;
  };
  std::vector<FrameJams> frames(10);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames[f].time = 1.0e-3 + 20e-6 * static_cast<double>(f);
    if (f >= 2 && f <= 6) frames[f].clusters.push_back(chain({1, 2, 3}, 1.0));
    if (f == 9) frames[f].clusters.push_back(chain({7, 8, 9}, 0.5));
  }
  const EventJams jams = group_event_clusters(std::move(frames));
  ASSERT_EQ(jams.clusters.size(), 2u);
  const JammedCluster& a = jams.clusters[0];
  EXPECT_EQ(a.particle_ids, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(a.first_seen, 1.04e-3);
  EXPECT_DOUBLE_EQ(a.last_seen, 1.12e-3);
  ASSERT_TRUE(a.formed_after && a.gone_by);
  EXPECT_DOUBLE_EQ(*a.formed_after, 1.02e-3);
  EXPECT_DOUBLE_EQ(*a.gone_by, 1.14e-3);
  EXPECT_NEAR(a.last_seen - a.first_seen, 80e-6, 1e-12);
  EXPECT_NEAR(*a.gone_by - *a.formed_after, 120e-6, 1e-12);
  const JammedCluster& b = jams.clusters[1];
  EXPECT_DOUBLE_EQ(b.first_seen, 1.18e-3);
  ASSERT_TRUE(b.formed_after.has_value());
  EXPECT_FALSE(b.gone_by.has_value());  // still there at the event's last frame
}

TEST(JamFormation, AJamSeenAtTheEventsEdgesIsFollowedUntilItIsGone) {
  // The event's frames all hold chain A: it formed before and broke after them. The two
  // frames before still hold it (the second with one particle swapped: Jaccard 5/7, above
  // the 2/3 that makes two sightings one jam), the third does not; after the event it is
  // gone at once.
  const auto chain = [](std::vector<std::int64_t> ids) {
    JammedCluster c;
    c.particle_ids = ids;
    c.min_contact_force = 1.0;
    return c;
  };
  std::vector<FrameJams> event(3);
  for (std::size_t f = 0; f < 3; ++f) {
    event[f].time = 2.0e-3 + 20e-6 * static_cast<double>(f);
    event[f].clusters.push_back(chain({1, 2, 3, 4, 5, 6}));
  }
  EventJams jams = group_event_clusters(std::move(event));
  ASSERT_EQ(jams.clusters.size(), 1u);
  EXPECT_FALSE(jams.clusters[0].formed_after.has_value());
  EXPECT_FALSE(jams.clusters[0].gone_by.has_value());
  std::vector<bool> following{true};
  FrameJams f1, f2, f3, after;
  f1.time = 1.98e-3;
  f1.clusters.push_back(chain({1, 2, 3, 4, 5, 6}));
  f2.time = 1.96e-3;
  f2.clusters.push_back(chain({1, 2, 3, 4, 5, 7}));  // 5 of 7: Jaccard 5/7, still the same jam
  f3.time = 1.94e-3;
  f3.clusters.push_back(chain({8, 9, 10}));
  EXPECT_TRUE(follow_jams(jams.clusters, following, f1, true));
  EXPECT_TRUE(follow_jams(jams.clusters, following, f2, true));
  EXPECT_FALSE(follow_jams(jams.clusters, following, f3, true));
  const JammedCluster& a = jams.clusters[0];
  EXPECT_DOUBLE_EQ(a.first_seen, 1.96e-3);
  ASSERT_TRUE(a.formed_after.has_value());
  EXPECT_DOUBLE_EQ(*a.formed_after, 1.94e-3);
  std::vector<bool> forward{true};
  after.time = 2.06e-3;
  EXPECT_FALSE(follow_jams(jams.clusters, forward, after, false));
  EXPECT_DOUBLE_EQ(jams.clusters[0].last_seen, 2.04e-3);
  ASSERT_TRUE(jams.clusters[0].gone_by.has_value());
  EXPECT_DOUBLE_EQ(*jams.clusters[0].gone_by, 2.06e-3);
  std::vector<bool> wrong;
  EXPECT_THROW(follow_jams(jams.clusters, wrong, after, false), std::invalid_argument);
}

}  // namespace test_jammed_clusters
