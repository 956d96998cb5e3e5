#pragma once
// A synthetic spreading case with planted truth, as a dump of the schema:
// a blade at constant speed over an 8 mm layer region, a base-force signal
// with a raised-cosine bump per jam over a noisy baseline, a final layer of
// discs on a lattice with sites left empty at random, and optionally
//   - marks: extra empty sites where a jam should leave its mark (on the
//     jam's footprint, or a given offset from the blade's rear face at the
//     jam's middle), with an extra empty probability the test chooses;
//   - chains: per jam a particle frame and three contact frames with a
//     vertical blade-particle-particle-base chain of a chosen size ratio, in
//     a weak background network.
// Everything is drawn from the case's seed, so a test's numbers are fixed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/synthetic_dump.hpp"
#include "tests/support/test_helpers.hpp"

namespace jam::testcase {

inline constexpr double speed = 0.05;         // [m/s]
inline constexpr double thickness = 2e-4;     // [m] blade
inline constexpr double gap = 3e-4;           // [m]
inline constexpr double start_x = 0.5e-3;     // [m] blade front at t = 0
inline constexpr double layer_x0 = 1e-3, layer_x1 = 9e-3, width = 1e-3;  // [m]
inline constexpr double sample_dt = 1e-4;     // [s] 10 steps of 1e-5 s
inline constexpr double baseline_force = 0.05, bump_force = 0.03, noise_force = 0.002;  // [N]
inline constexpr double lattice = 100e-6, disc_r = 45e-6;  // [m]
inline constexpr double empty_site = 0.3;  // background probability of an empty lattice site

inline double front_x(double t) { return start_x + speed * t; }

// With a start phase the blade rests for lift_time (lifting), accelerates
// uniformly for accel_time, then runs at `speed`; before that, from t = 0.
inline constexpr double lift_time = 0.01, accel_time = 0.02;  // [s]
inline double cruise_time(bool start_phase) { return start_phase ? lift_time + accel_time : 0.0; }
inline double path_x(bool start_phase, double x0, double t) {
  if (!start_phase) return x0 + speed * t;
  if (t < lift_time) return x0;
  const double a = speed / accel_time, s = t - lift_time;
  if (s < accel_time) return x0 + 0.5 * a * s * s;
  return x0 + 0.5 * speed * accel_time + speed * (s - accel_time);
}
// The time at which the front is at x, on the constant-speed part.
inline double cruise_t(bool start_phase, double x0, double x) {
  return cruise_time(start_phase) + (x - path_x(start_phase, x0, cruise_time(start_phase))) / speed;
}

struct PlantedJam {
  double t_mid = 0.0, duration = 0.0;  // [s] the bump spans t_mid -+ duration / 2
  double size_ratio = 1.0;             // of the planted chain (chains only)
  std::vector<std::int64_t> chain_ids;
  double y = 0.0;  // [m] the chain's (and its strip's) y
};

struct CaseOptions {
  std::uint32_t seed = 1;
  std::string base = "rough";
  std::size_t jams = 6;
  double long_fraction = 0.4;  // share of jams 7-14 ms long; the others 1.5-4 ms
  double mark_drop = 0.0;      // extra empty probability inside each mark
  std::optional<double> mark_offset;  // [m] mark centred at x_rear(t_mid) + offset; nullopt: the footprint
  double mark_width = 0.4e-3;          // [m] with mark_offset
  bool chains = false;
  // chains: size ratio = 1.1 + ratio_per_ms * duration / 1 ms (+- 0.1 uniform); < 0: uniform 1 .. 2.5, unrelated
  double ratio_per_ms = 0.12;
  double x_rear_max = layer_x1 - 0.3e-3;  // [m] last jam middle (room for an offset mark)
  double layer_width = width;             // [m] along y
  // The mark only within -+ strip_half_width of the chain's y (nullopt: the whole width).
  std::optional<double> strip_half_width;
  // Share of the filled sites of a mark that are emptied (beside mark_drop).
  double mark_remove = 0.0;
  // Chains at a random y (else mid-width).
  bool random_chain_y = false;
  // The blade lifts and accelerates first (lift_time, accel_time), from
  // its rear face just before the layer's start, over a full deposit (the
  // first start_deposit of the layer has no empty site), with two strong
  // peaks on the signal during that phase.
  bool start_phase = false;
  double start_deposit = 0.6e-3;  // [m]
};

struct SyntheticCase {
  testdump::Truth truth;
  std::vector<PlantedJam> jams;
};

inline SyntheticCase make_case(const CaseOptions& o) {
  jam::testing::Rng rng(o.seed);
  auto gauss = [&] {
    const double u1 = rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  SyntheticCase sc;
  const double W = o.layer_width;
  const double x0 = o.start_phase ? layer_x0 + thickness - 0.1e-3 : start_x;
  const double t_cruise = cruise_time(o.start_phase);
  const auto fx = [&](double t) { return path_x(o.start_phase, x0, t); };
  // Jams: one per slot of the layer, away from the slot edges (and after the start phase).
  const double lo = std::max(layer_x0 + 0.3e-3, fx(t_cruise) - thickness + 0.3e-3), hi = o.x_rear_max;
  const double slot = (hi - lo) / static_cast<double>(o.jams);
  for (std::size_t k = 0; k < o.jams; ++k) {
    PlantedJam j;
    const bool is_long = rng.uniform() < o.long_fraction;
    j.duration = is_long ? rng.uniform(7e-3, 14e-3) : rng.uniform(1.5e-3, 4e-3);
    const double x_rear = lo + slot * (static_cast<double>(k) + rng.uniform(0.2, 0.8));
    j.t_mid = std::round(cruise_t(o.start_phase, x0, x_rear + thickness) / 1e-5) * 1e-5;
    j.y = o.random_chain_y ? rng.uniform(0.3e-3, W - 0.3e-3) : 0.5 * W;
    j.size_ratio = o.ratio_per_ms >= 0.0 ? 1.1 + o.ratio_per_ms * j.duration / 1e-3 + rng.uniform(-0.1, 0.1)
                                         : rng.uniform(1.0, 2.5);
    sc.jams.push_back(j);
  }
  const double t_last = cruise_t(o.start_phase, x0, layer_x1 + 0.7e-3);
  // The start phase's peaks: the heap set moving, not jams at the gap.
  std::vector<PlantedJam> start_peaks;
  if (o.start_phase)
    for (const double at : {0.5 * lift_time, lift_time + 0.6 * accel_time}) {
      PlantedJam p;
      p.t_mid = at;
      p.duration = 3e-3;
      start_peaks.push_back(p);
    }

  testdump::Truth& t = sc.truth;
  testdump::Options& op = t.options;
  op.contacts = o.chains;
  op.timeseries = true;
  op.gap_height = gap;
  op.layer_x_min = layer_x0;
  op.layer_x_max = layer_x1;
  op.blade_speed = speed;
  op.blade_thickness = thickness;
  op.blade_start_x = x0;
  op.motion_start_time = o.start_phase ? lift_time : 0.0;
  op.d90 = 2.0 * disc_r;
  op.base_type = o.base;
  t.edges = {12e-3, W, 2e-3};
  t.origin = {0.0, 0.0, 0.0};
  t.config = "# synthetic spreading case\n";

  // Signal: baseline + bumps + noise, pushing down on the base (F_z < 0 under load).
  for (std::int64_t step = 0; static_cast<double>(step) * 1e-5 <= t_last; step += 10) {
    const double time = static_cast<double>(step) * 1e-5;
    double f = baseline_force + noise_force * gauss();
    for (const PlantedJam& j : sc.jams) {
      const double s = (time - (j.t_mid - 0.5 * j.duration)) / j.duration;
      if (s > 0.0 && s < 1.0) f += bump_force * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * s));
    }
    for (const PlantedJam& j : start_peaks) {
      const double s = (time - (j.t_mid - 0.5 * j.duration)) / j.duration;
      if (s > 0.0 && s < 1.0) f += 3.0 * bump_force * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * s));
    }
    t.sample_steps.push_back(step);
    t.sample_times.push_back(time);
    t.base_force.insert(t.base_force.end(), {0.0, 0.0, -f});
    t.blade_force.insert(t.blade_force.end(), {-0.5 * f, 0.0, 0.0});
    t.blade_position.insert(t.blade_position.end(), {fx(time), 0.0, gap});
  }
  op.samples = t.sample_steps.size();

  // Layer sites and which are empty.
  auto in_mark = [&](double x, double y) {
    for (const PlantedJam& j : sc.jams) {
      double a, b;
      if (o.mark_offset) {
        a = fx(j.t_mid) - thickness + *o.mark_offset - 0.5 * o.mark_width;
        b = a + o.mark_width;
      } else {
        a = fx(j.t_mid - 0.5 * j.duration) - thickness;
        b = fx(j.t_mid + 0.5 * j.duration);
      }
      if (o.strip_half_width && std::abs(y - j.y) >= *o.strip_half_width) continue;
      if (x >= a && x < b) return true;
    }
    return false;
  };
  struct Site {
    double x, y;
    bool filled;
  };
  std::vector<Site> sites;
  for (double x = layer_x0 + 0.5 * lattice; x < layer_x1; x += lattice)
    for (double y = 0.5 * lattice; y < W; y += lattice) {
      const bool mark = in_mark(x, y);
      double p = empty_site + (mark ? o.mark_drop : 0.0);
      if (mark) p += (1.0 - p) * o.mark_remove;
      if (o.start_phase && x < layer_x0 + o.start_deposit) p = 0.0;
      sites.push_back({x, y, rng.uniform() >= p});
    }

  // Slots: the sites' discs, then two chain particles per jam.
  std::vector<double> radius(sites.size(), disc_r);
  if (o.chains) {
    for (PlantedJam& j : sc.jams) {
      const double d_small = gap / (1.0 + j.size_ratio);
      j.chain_ids = {static_cast<std::int64_t>(radius.size()), static_cast<std::int64_t>(radius.size() + 1)};
      radius.push_back(0.5 * j.size_ratio * d_small);
      radius.push_back(0.5 * d_small);
    }
  }
  const std::size_t n = radius.size();
  op.slots = n;
  t.radius = radius;
  t.species.assign(n, 0);
  std::vector<double> heap(3 * n);
  for (std::size_t s = 0; s < n; ++s) {
    heap[3 * s] = rng.uniform(10e-3, 11.8e-3);
    heap[3 * s + 1] = rng.uniform(0.0, W);
    heap[3 * s + 2] = rng.uniform(0.6e-3, 1.9e-3);  // above the cut: not layer
  }
  std::vector<double> layer = heap;
  for (std::size_t s = 0; s < sites.size(); ++s)
    if (sites[s].filled) {
      layer[3 * s] = sites[s].x;
      layer[3 * s + 1] = sites[s].y;
      layer[3 * s + 2] = disc_r;
    }

  auto add_frame = [&](double time, const std::vector<double>& p) {
    const auto step = static_cast<std::int64_t>(std::llround(time / 1e-5));
    t.particle_steps.push_back(step);
    t.particle_times.push_back(static_cast<double>(step) * 1e-5);
    std::vector<std::int64_t> ids(n);
    for (std::size_t s = 0; s < n; ++s) ids[s] = static_cast<std::int64_t>(s);
    t.ids.push_back(ids);
    t.position.push_back(p);
    t.velocity.emplace_back(3 * n, 0.0);
    t.angular_velocity.emplace_back(3 * n, 0.0);
  };
  add_frame(0.0, heap);
  if (o.chains) {
    t.offsets.push_back(0);
    for (const PlantedJam& j : sc.jams) {
      std::vector<double> p = layer;
      const double x = fx(j.t_mid) - 0.5 * thickness, y = j.y;
      const auto a = static_cast<std::size_t>(j.chain_ids[0]), b = static_cast<std::size_t>(j.chain_ids[1]);
      p[3 * a] = x;
      p[3 * a + 1] = y;
      p[3 * a + 2] = gap - radius[a];
      p[3 * b] = x;
      p[3 * b + 1] = y;
      p[3 * b + 2] = radius[b];
      add_frame(j.t_mid, p);
      for (const double dt : {-0.25 * j.duration, 0.0, 0.25 * j.duration}) {
        const auto step = static_cast<std::int64_t>(std::llround((j.t_mid + dt) / 1e-5));
        t.contact_steps.push_back(step);
        t.contact_times.push_back(static_cast<double>(step) * 1e-5);
        auto contact = [&](std::int64_t ia, std::int64_t ib, double fz, double pz) {
          t.pair.insert(t.pair.end(), {ia, ib});
          t.normal_force.insert(t.normal_force.end(), {0.0, 0.0, fz});
          t.tangential_force.insert(t.tangential_force.end(), {0.1 * std::abs(fz), 0.0, 0.0});
          t.point.insert(t.point.end(), {x, y, pz});
          t.overlap.push_back(1e-7);
        };
        const double f = 2.0 * bump_force;
        contact(j.chain_ids[0], testdump::sc::blade_wall_id, -f, gap);
        contact(j.chain_ids[0], j.chain_ids[1], 0.9 * f, 2.0 * radius[b]);
        contact(j.chain_ids[1], testdump::sc::base_wall_id, 1.1 * f, 0.0);
        // The weak network of the layer behind the blade.
        for (std::size_t s = 0; s + 1 < sites.size() && s < 60; s += 2)
          contact(static_cast<std::int64_t>(s), static_cast<std::int64_t>(s + 1), 1e-4 * (1.0 + rng.uniform()), disc_r);
        t.offsets.push_back(static_cast<std::int64_t>(t.overlap.size()));
      }
    }
    op.contact_frames = t.contact_steps.size();
  }
  add_frame(t_last, layer);
  op.particle_frames = t.particle_steps.size();
  return sc;
}

inline std::string write_case(const SyntheticCase& c, const std::string& path) {
  testdump::Writer w(path, c.truth);
  w.write_all();
  return path;
}

}  // namespace jam::testcase
