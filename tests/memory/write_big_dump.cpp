// Writes a large spreading dump frame by frame, never holding more than one frame, for the
// memory test of `jamscope analyse` (memory_bounded.sh) and scripts/bench-memory:
//   write_big_dump OUT.h5 PARTICLES PARTICLE_FRAMES CONTACT_FRAMES CONTACTS_PER_FRAME
// A bed of PARTICLES spheres over a 10 mm layer, a blade at 0.05 m/s over the whole
// record, PARTICLE_FRAMES particle frames (1 ms apart) and CONTACT_FRAMES contact frames
// spread over the same time, each a random network of CONTACTS_PER_FRAME contacts (10 % on
// the walls), and a base-force signal every 0.1 ms with three planted jams that last 20 %,
// 10 % and 5 % of the record: the analysis then searches a third of the contact frames.
// Random values compress little, so the file is about as large as its data.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tests/support/synthetic_dump.hpp"

namespace td = jam::testdump;

namespace {

std::size_t count_arg(const char* text, const char* name) {
  std::size_t v = 0;
  const std::string s(text);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v == 0) {
    std::cerr << "write_big_dump: " << name << ": expected a positive integer, got '" << s << "'\n";
    std::exit(2);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: write_big_dump OUT.h5 PARTICLES PARTICLE_FRAMES CONTACT_FRAMES CONTACTS_PER_FRAME\n";
    return 2;
  }
  const std::string out = argv[1];
  const std::size_t n = count_arg(argv[2], "PARTICLES"), frames = count_arg(argv[3], "PARTICLE_FRAMES"),
                    contact_frames = count_arg(argv[4], "CONTACT_FRAMES"),
                    per_frame = count_arg(argv[5], "CONTACTS_PER_FRAME");
  td::Options o;
  o.slots = n;
  o.particle_frames = 0;
  o.contact_frames = 0;
  o.samples = 0;
  o.blade_speed = 0.05;
  o.blade_start_x = 0.0;
  o.motion_start_time = 0.0;
  o.gap_height = 1.0e-4;
  o.layer_x_min = 1.0e-3;
  o.layer_x_max = 9.0e-3;
  td::Truth t = td::make_truth(o);
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (auto& r : t.radius) r = 2.0e-5 + 2.0e-5 * unit(rng);
  t.edges = {12.0e-3, 1.0e-3, 2.0e-3};
  t.origin = {-1.0e-3, 0.0, 0.0};

  const double frame_dt = 1.0e-3;  // [s]
  const double duration = frame_dt * static_cast<double>(frames - 1);
  const auto step_of = [&](double time) { return static_cast<std::int64_t>(std::llround(time / t.dt)); };
  td::Writer w(out, t);
  w.header();

  // Wall signals first (small): a noisy baseline with three raised-cosine jams.
  {
    struct Jam {
      double middle, length;
    };
    const Jam jams[] = {{0.30 * duration, 0.20 * duration}, {0.65 * duration, 0.10 * duration},
                        {0.85 * duration, 0.05 * duration}};
    std::normal_distribution<double> noise(0.0, 0.002);
    std::vector<std::int64_t> steps;
    std::vector<double> times, base, blade, blade_pos;
    for (double time = 0.0; time <= duration; time += 1.0e-4) {
      double f = 0.05 + noise(rng);
      for (const Jam& j : jams) {
        const double u = (time - j.middle) / (0.5 * j.length);
        if (std::abs(u) < 1.0) f += 0.03 * 0.5 * (1.0 + std::cos(std::numbers::pi * u));
      }
      steps.push_back(step_of(time));
      times.push_back(time);
      base.insert(base.end(), {0.0, 0.0, -f});  // the push on the base is along -z
      blade.insert(blade.end(), {0.2 * f, 0.0, 0.0});
      blade_pos.insert(blade_pos.end(), {o.blade_start_x + o.blade_speed * time, 0.0, o.gap_height});
    }
    w.append_samples(steps, times, base, blade, blade_pos);
  }

  std::vector<std::int64_t> ids(n);
  for (std::size_t s = 0; s < n; ++s) ids[s] = static_cast<std::int64_t>(s + 1);
  std::vector<double> x(3 * n), v(3 * n), omega(3 * n);
  std::vector<std::int64_t> pair(2 * per_frame);
  std::vector<double> fn(3 * per_frame), ft(3 * per_frame), point(3 * per_frame), overlap(per_frame);
  std::uniform_int_distribution<std::size_t> any(0, n - 1);
  std::int64_t rows = 0;
  std::size_t next_contact = 0;
  const auto contact_time = [&](std::size_t j) {
    return contact_frames == 1 ? 0.0 : duration * static_cast<double>(j) / static_cast<double>(contact_frames - 1);
  };
  for (std::size_t k = 0; k < frames; ++k) {
    const double time = frame_dt * static_cast<double>(k);
    // Contact frames up to this particle frame, each with its own network.
    for (; next_contact < contact_frames && contact_time(next_contact) <= time + 1e-12; ++next_contact) {
      for (std::size_t c = 0; c < per_frame; ++c) {
        const std::size_t a = any(rng);
        std::size_t b = any(rng);
        if (b == a) b = (a + 1) % n;
        pair[2 * c] = ids[a];
        const double wall = unit(rng);
        pair[2 * c + 1] = wall < 0.05 ? jam::schema::base_wall_id : wall < 0.10 ? jam::schema::blade_wall_id : ids[b];
        for (int d = 0; d < 3; ++d) {
          fn[3 * c + d] = 1.0e-4 * (unit(rng) - 0.5);
          ft[3 * c + d] = 3.0e-5 * (unit(rng) - 0.5);
          point[3 * c + d] = t.origin[d] + t.edges[d] * unit(rng);
        }
        overlap[c] = 1.0e-7 * unit(rng);
      }
      rows += static_cast<std::int64_t>(per_frame);
      w.append_contact_frame(step_of(contact_time(next_contact)), contact_time(next_contact), pair, fn, ft, point,
                             overlap, rows);
    }
    for (std::size_t s = 0; s < n; ++s) {
      x[3 * s] = 10.0e-3 * unit(rng);
      x[3 * s + 1] = 1.0e-3 * unit(rng);
      x[3 * s + 2] = t.radius[s] + 1.5e-4 * unit(rng);
      for (int d = 0; d < 3; ++d) {
        v[3 * s + d] = 1.0e-2 * (unit(rng) - 0.5);
        omega[3 * s + d] = 10.0 * (unit(rng) - 0.5);
      }
    }
    w.append_particle_frame(step_of(time), time, ids, x, v, omega);
    w.flush();
  }
  w.close();
  return 0;
}
