// The angle of repose measured on synthetic heaps of known angle: conical heaps of the
// paper's sizes (its 13-class sand, D50 140 um) at several angles, with and without a rough
// surface, off-centre, not quite conical; ridges in a periodic box; the solid fraction of a
// lattice heap; and the named errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "analysis/repose/repose_angle.hpp"
#include "analysis/repose/repose_outputs.hpp"
#include "sim/schema/errors.hpp"

namespace test_repose {

using jam::repose::HeapInput;
using jam::repose::measure_repose;
using jam::repose::Repose;
using jam::repose::ReposeParams;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The paper's 13 log-spaced sizes with log-normal number fractions about 138 um
// (docs/model-notes.md), drawn by inverse CDF.
double paper_diameter(std::mt19937_64& rng) {
  static const std::vector<double> cdf = [] {
    std::vector<double> w, c;
    double s = 0.0;
    for (int i = 0; i < 13; ++i) {
      const double d = std::pow(10.0, 1.90 + 0.06 * i);
      const double z = std::log(d / 138.0) / 0.27;
      w.push_back(std::exp(-0.5 * z * z));
      s += w.back();
    }
    double acc = 0.0;
    for (double x : w) c.push_back(acc += x / s);
    return c;
  }();
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  int i = 0;
  while (i < 12 && u > cdf[i]) ++i;
  return std::pow(10.0, 1.90 + 0.06 * i) * 1e-6;
}

struct HeapShape {
  double angle_deg = 42.0;
  double wobble_deg = 0.0;  // angle = angle_deg + wobble cos(2 azimuth): not quite a cone
  double base_radius = 4.5e-3;
  double cx = 0.0, cy = 0.0;
  double roughness = 0.0;  // [m] amplitude of a bumpy surface (wavelength 8 D50)
  double base_z = 0.0;
  double fill = 0.55;      // particle volume over heap volume, about a poured packing
  unsigned seed = 1;
};

// Particle centres drawn uniformly inside the heap (overlaps allowed: the measurement only
// reads tops, and the number density gives the fill), each kept when its top lies under
// the heap's surface there.
HeapInput cone(const HeapShape& s) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const double tan_max = std::tan((s.angle_deg + std::abs(s.wobble_deg)) * kDeg);
  const double H = s.base_radius * std::tan(s.angle_deg * kDeg);
  const double volume = kPi * s.base_radius * s.base_radius * H / 3.0;
  const double mean_particle = kPi / 6.0 * std::pow(150e-6, 3);  // near E[d^3] of the PSD
  const std::size_t n = static_cast<std::size_t>(s.fill * volume / mean_particle);
  const double lambda = 8.0 * 140e-6;
  const double ph1 = 2 * kPi * u01(rng), ph2 = 2 * kPi * u01(rng);
  HeapInput h;
  h.source = "synthetic-cone.h5";
  h.base_z = s.base_z;
  h.base_from = "test";
  std::size_t tries = 0;
  while (h.position.size() < n && ++tries < 50 * n) {
    const double x = s.base_radius * 1.2 * u(rng), y = s.base_radius * 1.2 * u(rng);
    const double rho = std::hypot(x, y);
    const double az = std::atan2(y, x);
    const double t = std::tan((s.angle_deg + s.wobble_deg * std::cos(2 * az)) * kDeg);
    const double rough = s.roughness * std::sin(2 * kPi * x / lambda + ph1) * std::sin(2 * kPi * y / lambda + ph2);
    const double surface = H - rho * t + rough;
    const double d = paper_diameter(rng);
    const double z = (H + s.roughness) * u01(rng) + 0.5 * d;
    if (z + 0.5 * d > surface || rho * tan_max > H + s.roughness + 0.01) continue;
    h.position.push_back({s.cx + x, s.cy + y, s.base_z + z});
    h.radius.push_back(0.5 * d);
  }
  return h;
}

// A ridge filling a periodic width: slopes at left_deg (x < 0) and right_deg.
HeapInput ridge(double left_deg, double right_deg, double roughness, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double W = 3e-3, H = 3.5e-3;
  const double xl = H / std::tan(left_deg * kDeg), xr = H / std::tan(right_deg * kDeg);
  const double area = 0.5 * H * (xl + xr);
  const std::size_t n = static_cast<std::size_t>(0.55 * area * W / (kPi / 6.0 * std::pow(150e-6, 3)));
  HeapInput h;
  h.source = "synthetic-ridge.h5";
  h.base_z = 0.0;
  h.base_from = "test";
  h.period_y = W;
  const double lambda = 8.0 * 140e-6, ph = 2 * kPi * u01(rng);
  while (h.position.size() < n) {
    const double x = -xl + (xl + xr) * u01(rng), y = W * u01(rng);
    const double d = paper_diameter(rng);
    const double z = (H + roughness) * u01(rng) + 0.5 * d;
    const double rough = roughness * std::sin(2 * kPi * x / lambda + ph) * std::sin(2 * kPi * y / W * 3.0);
    const double surface = (x < 0 ? H + x * std::tan(left_deg * kDeg) : H - x * std::tan(right_deg * kDeg)) + rough;
    if (z + 0.5 * d > surface) continue;
    h.position.push_back({x + 1e-3, y, z});
    h.radius.push_back(0.5 * d);
  }
  return h;
}

double deg(double rad) { return rad / kDeg; }

TEST(Repose, ConesOfThePapersSizesAtKnownAngles) {
  for (double angle : {25.0, 32.0, 42.0, 50.0}) {
    for (double rough : {0.0, 140e-6}) {
      HeapShape s;
      s.angle_deg = angle;
      s.roughness = rough;
      s.seed = static_cast<unsigned>(angle * 10 + (rough > 0 ? 1 : 0));
      // Keep the slope about as long at every angle: a low heap is a wide one.
      s.base_radius = angle < 35 ? 5.5e-3 : 4.5e-3;
      const Repose r = measure_repose(cone(s), ReposeParams{});
      SCOPED_TRACE("angle " + std::to_string(angle) + ", roughness " + std::to_string(rough));
      EXPECT_EQ(r.geometry, "cone");
      EXPECT_EQ(r.fitted_directions, 8u);
      EXPECT_NEAR(deg(r.angle_mean), angle, 1.5);
      EXPECT_LT(deg(r.angle_spread), 2.5);
      EXPECT_GT(r.r_squared, 0.97);
      EXPECT_GE(r.fit_span_diameters, 15.0);
      EXPECT_NEAR(r.axis_x, 0.0, 3e-4);
      EXPECT_NEAR(r.axis_y, 0.0, 3e-4);
      EXPECT_NEAR(r.heap_height, s.base_radius * std::tan(angle * kDeg), 3.0 * 140e-6 + rough);
      EXPECT_NEAR(r.base_radius, s.base_radius, 0.1 * s.base_radius);
    }
  }
}

TEST(Repose, FindsAnOffCentreAxisOnARaisedBase) {
  HeapShape s;
  s.cx = 2.3e-3;
  s.cy = -1.1e-3;
  s.base_z = 7e-4;
  s.seed = 7;
  const Repose r = measure_repose(cone(s), ReposeParams{});
  EXPECT_NEAR(r.axis_x, s.cx, 3e-4);
  EXPECT_NEAR(r.axis_y, s.cy, 3e-4);
  EXPECT_NEAR(deg(r.angle_mean), 42.0, 1.5);
}

TEST(Repose, GrainsNotOnTheHeapAreLeftOut) {
  // Grains still falling above the apex, and a clump left in a funnel's throat: neither
  // touches the heap, so neither may set its height.
  HeapShape s;
  s.seed = 13;
  HeapInput h = cone(s);
  // The synthetic heap's centres are random, not a packing: a few grains touch no other.
  const std::size_t loose = measure_repose(h, ReposeParams{}).not_connected;
  const double H = s.base_radius * std::tan(42 * kDeg);
  std::size_t extra = 0;
  for (int k = 0; k < 30; ++k, ++extra) {
    h.position.push_back({1e-4 * k, -2e-4 * (k % 3), H + 1.5e-3 + 4e-4 * k});
    h.radius.push_back(70e-6);
  }
  for (int k = 0; k < 24; ++k, ++extra) {  // a touching ring, 2 mm across, 3 mm above the apex
    const double a = 2 * kPi * k / 24.0;
    h.position.push_back({1e-3 * std::cos(a), 1e-3 * std::sin(a), H + 3e-3});
    h.radius.push_back(140e-6);
  }
  const Repose r = measure_repose(h, ReposeParams{});
  EXPECT_EQ(r.not_connected, loose + extra);
  EXPECT_NEAR(deg(r.angle_mean), 42.0, 1.5);
  EXPECT_LT(r.heap_height, H + 3.0 * 140e-6);
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("not connected to the base") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Repose, AHeapThatIsNotQuiteConicalGivesItsMeanAndItsSpread) {
  HeapShape s;
  s.wobble_deg = 5.0;  // 37 deg along y, 47 deg along x
  s.seed = 11;
  const Repose r = measure_repose(cone(s), ReposeParams{});
  EXPECT_NEAR(deg(r.angle_mean), 42.0, 1.5);
  EXPECT_GT(deg(r.angle_spread), 2.5);
  // Sector 0 (0-45 deg) is steeper than sector 2 (90-135 deg).
  EXPECT_GT(deg(r.directions[0].angle), deg(r.directions[2].angle) + 4.0);
}

TEST(Repose, RidgesInAPeriodicBoxGiveBothSides) {
  for (double rough : {0.0, 140e-6}) {
    const Repose r = measure_repose(ridge(38.0, 46.0, rough, 3), ReposeParams{});
    SCOPED_TRACE("roughness " + std::to_string(rough));
    EXPECT_EQ(r.geometry, "ridge");
    ASSERT_EQ(r.directions.size(), 2u);
    EXPECT_EQ(r.directions[0].name, "-x");
    EXPECT_NEAR(deg(r.directions[0].angle), 38.0, 1.5);
    EXPECT_NEAR(deg(r.directions[1].angle), 46.0, 1.5);
    EXPECT_NEAR(deg(r.angle_mean), 42.0, 1.5);
    EXPECT_NEAR(r.axis_x, 1e-3, 3e-4);
  }
}

// The funnel test's heap sits in a box periodic along y, 3.2 base radii wide: it is a
// cone, not a ridge, because its upper half covers a third of the period only.
TEST(Repose, AConeInAPeriodicBoxIsStillACone) {
  HeapShape s;
  s.angle_deg = 38.0;
  s.cx = 7.2e-3;
  s.cy = 7.2e-3;
  s.seed = 11;
  HeapInput h = cone(s);
  h.period_y = 3.2 * s.base_radius;
  const Repose r = measure_repose(h, ReposeParams{});
  EXPECT_EQ(r.geometry, "cone");
  EXPECT_EQ(r.directions.size(), 8u);
  EXPECT_NEAR(deg(r.angle_mean), 38.0, 1.5);
  EXPECT_NEAR(r.axis_y, s.cy, 3e-4);
}

TEST(Repose, SolidFractionOfALatticeHeapIsPiOverSix) {
  // Equal spheres touching on a simple cubic lattice: solid fraction pi/6 = 0.5236.
  const double d = 150e-6, R = 5e-3, H = R * std::tan(40 * kDeg);
  HeapInput h;
  h.source = "lattice.h5";
  h.base_z = 0.0;
  h.base_from = "test";
  for (double z = 0.5 * d; z < H; z += d)
    for (double x = -R; x <= R; x += d)
      for (double y = -R; y <= R; y += d)
        if (z + 0.5 * d <= H - std::hypot(x, y) * std::tan(40 * kDeg)) {
          h.position.push_back({x, y, z});
          h.radius.push_back(0.5 * d);
        }
  ReposeParams p;
  p.particle_density = 2650.0;
  const Repose r = measure_repose(h, p);
  ASSERT_TRUE(r.solid_fraction.has_value());
  EXPECT_NEAR(*r.solid_fraction, kPi / 6.0, 0.02);
  EXPECT_NEAR(*r.bulk_density, 2650.0 * kPi / 6.0, 2650.0 * 0.02);
  EXPECT_GT(r.core_particles, 1000u);
  EXPECT_NEAR(deg(r.angle_mean), 40.0, 2.0);  // a staircase surface, sampled at its steps
}

TEST(Repose, BadInputGetsNamedErrors) {
  HeapInput empty;
  empty.source = "empty.h5";
  empty.base_z = 0.0;
  try {
    measure_repose(empty, ReposeParams{});
    FAIL() << "no particles accepted";
  } catch (const jam::Error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got none"), std::string::npos) << e.what();
  }

  HeapShape s;
  HeapInput no_base = cone(s);
  no_base.base_z.reset();
  try {
    measure_repose(no_base, ReposeParams{});
    FAIL() << "no base accepted";
  } catch (const jam::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/parameters/base_top_z"), std::string::npos) << e.what();
  }

  // Three grains are no heap: no window holds four bins.
  HeapInput tiny;
  tiny.source = "tiny.h5";
  tiny.base_z = 0.0;
  tiny.position = {{0, 0, 7e-5}, {2e-4, 0, 7e-5}, {1e-4, 0, 2e-4}};
  tiny.radius = {7e-5, 7e-5, 7e-5};
  try {
    measure_repose(tiny, ReposeParams{});
    FAIL() << "a three-grain heap accepted";
  } catch (const jam::Error& e) {
    EXPECT_NE(std::string(e.what()).find("tiny.h5: heap too small to fit"), std::string::npos) << e.what();
  }

  // Everything under the base.
  HeapInput sunk = cone(s);
  sunk.base_z = 1.0;
  EXPECT_THROW(measure_repose(sunk, ReposeParams{}), jam::Error);

  ReposeParams bad;
  bad.fit_low = 0.8;
  bad.fit_high = 0.2;
  try {
    measure_repose(cone(s), bad);
    FAIL() << "an inverted fit window accepted";
  } catch (const jam::ConfigError& e) {
    EXPECT_EQ(e.key(), "fit_window");
  }
}

TEST(Repose, OutputsHoldTheMeasuredNumbers) {
  HeapShape s;
  s.seed = 5;
  const Repose r = measure_repose(cone(s), ReposeParams{});
  const jam::repose::FrameInfo info{3, 4, 0.25};
  const nlohmann::json j = jam::repose::repose_json(r, info);
  EXPECT_NEAR(j["angle_deg"].get<double>(), deg(r.angle_mean), 1e-12);
  EXPECT_EQ(j["angle_by_direction"].size(), 8u);
  EXPECT_EQ(j["input"]["frame"].get<std::size_t>(), 3u);
  EXPECT_TRUE(j["bulk_density"].is_null());  // no density given
  EXPECT_EQ(j["fit_window"]["height_fraction_min"].get<double>(), 0.2);
  const std::string csv = jam::repose::repose_profile_csv(r);
  EXPECT_EQ(csv.rfind("direction,r,height,count,in_fit\n", 0), 0u);
  std::size_t in_fit = 0;
  for (std::size_t p = csv.find(",1\n"); p != std::string::npos; p = csv.find(",1\n", p + 1)) ++in_fit;
  std::size_t bins = 0;
  for (const auto& d : r.directions) bins += d.bins;
  EXPECT_EQ(in_fit, bins);
  const auto png = jam::repose::repose_profile_png(r);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  const std::string page = jam::repose::repose_page(r, info, png);
  EXPECT_NE(page.find("Angle of repose"), std::string::npos);
}

}  // namespace test_repose
