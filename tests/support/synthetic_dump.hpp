#pragma once
// A complete, small, valid dump in schema v1, written the way the solver's writer does
// (extendible datasets, one append per frame, a flush after each particle frame), with
// its exact contents kept beside it for round-trip checks, and a switch that breaks one
// thing so each check of the reader can be shown to fire.
//
// Clocks (time_step 1e-5 s): particle frames every 1000 steps, contact frames every 400
// (so most are between particle frames), wall samples every 25. Slot 2 is emptied (id -1,
// NaN position) from frame 1 on; ids are 100 + slot, so ids and slots differ.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "sim/schema/h5_file.hpp"
#include "sim/schema/schema.hpp"

namespace jam::testdump {

namespace sc = jam::schema;

enum class Break {
  none,
  position_unit,           // position/value unit "mm"
  time_unit,               // position/time unit "ms"
  blade_force_unit,        // blade_force/value unit "kN"
  velocity_shape,          // velocity/value rows [N, 2]
  radius_missing,          // no /particles/grains/radius
  position_value_missing,  // no /particles/grains/position/value
  overlap_missing,         // no /contacts/overlap
  h5md_version,            // /h5md version {1, 0}
  particle_time_order,     // particle times 1 and 2 swapped
  contact_time_order,      // contact times 1 and 2 swapped
  timeseries_time_order,   // time[5] = time[4]
  base_force_nan,          // NaN in base_force row 7, z
  blade_force_inf,         // +Inf in blade_force row 3, x
  timeseries_short,        // blade_force/value one row short
  contact_offset,          // last offset one short of M
  contact_force_nan,       // NaN in the first normal force of contact frame 2
  position_nan,            // NaN position of slot 0 (occupied) in frame 1
  base_type,               // base_type "bumpy"
};

struct Options {
  std::size_t slots = 6;
  std::size_t particle_frames = 3;
  std::size_t contact_frames = 5;
  std::size_t contacts_per_frame = 5;  // frame 1 has none, the others vary around this
  std::size_t samples = 40;
  std::size_t config_bytes = 300;  // > 65536 exercises dense attribute storage
  bool contacts = true;
  bool timeseries = true;
  bool parameters = true;
  bool observables = false;
  bool all_parameters = true;       // false: leave out d90 and seed
  bool float32_velocities = false;  // velocity and angular_velocity as float32
  Break breaks = Break::none;
  std::size_t chunk_rows = 0;  // rows per chunk of the extendible datasets; 0: the writer's choice
  // /parameters values the layer tests vary.
  double gap_height = 1.0e-4;
  double layer_x_min = 5.0e-4, layer_x_max = 1.5e-3;
  // /parameters values the pooled tests vary.
  double blade_speed = 5.0e-3, blade_thickness = 2.0e-4, blade_start_x = 1.0e-4;
  double motion_start_time = 0.002, d90 = 6.5e-5;
  std::string base_type = "rough";
};

// What the file holds, flat and row-major like the datasets.
struct Truth {
  Options options;
  double dt = 1e-5;
  std::vector<std::int64_t> particle_steps;
  std::vector<double> particle_times;
  std::vector<std::vector<std::int64_t>> ids;  // [T][N]
  std::vector<std::vector<double>> position;   // [T][N*3]
  std::vector<std::vector<double>> velocity;   // [T][N*3]
  std::vector<std::vector<double>> angular_velocity;
  std::vector<double> radius;         // [N]
  std::vector<std::int32_t> species;  // [N]
  std::vector<double> edges{2.0e-3, 1.0e-3, 1.5e-3};
  std::vector<double> origin{-1.0e-4, 0.0, 0.0};

  std::vector<std::int64_t> contact_steps;
  std::vector<double> contact_times;
  std::vector<std::int64_t> offsets;     // [C+1]
  std::vector<std::int64_t> pair;        // [M*2]
  std::vector<double> normal_force;      // [M*3]
  std::vector<double> tangential_force;  // [M*3]
  std::vector<double> point;             // [M*3]
  std::vector<double> overlap;           // [M]

  std::vector<std::int64_t> sample_steps;
  std::vector<double> sample_times;
  std::vector<double> base_force, blade_force, blade_position;  // [S*3]

  std::string config;
};

// Deterministic values with full mantissas, so "exact" round trips test every bit.
inline double wiggle(double a, double b) { return std::sin(a * 12.9898 + b * 78.233) * 0.5; }

inline Truth make_truth(const Options& o) {
  Truth t;
  t.options = o;
  const std::size_t n = o.slots;
  for (std::size_t s = 0; s < n; ++s) {
    t.radius.push_back(2.0e-5 + 1.0e-6 * static_cast<double>(s) +
                       1e-9 * wiggle(1.0, static_cast<double>(s)));
    t.species.push_back(static_cast<std::int32_t>(s % 2));
  }
  for (std::size_t k = 0; k < o.particle_frames; ++k) {
    const auto step = static_cast<std::int64_t>(1000 * k);
    t.particle_steps.push_back(step);
    t.particle_times.push_back(static_cast<double>(step) * t.dt);
    std::vector<std::int64_t> ids(n);
    std::vector<double> p(3 * n), v(3 * n), w(3 * n);
    for (std::size_t s = 0; s < n; ++s) {
      const bool empty = k >= 1 && s == 2;
      ids[s] = empty ? sc::empty_slot_id : static_cast<std::int64_t>(100 + s);
      for (std::size_t c = 0; c < 3; ++c) {
        const double ks = static_cast<double>(k), ss = static_cast<double>(s),
                     cc = static_cast<double>(c);
        p[3 * s + c] = empty ? std::numeric_limits<double>::quiet_NaN()
                             : 1.0e-3 * (0.5 + wiggle(ss + 0.1 * cc, ks));
        v[3 * s + c] = 1.0e-2 * wiggle(ss + 7.0, ks + cc);
        w[3 * s + c] = 10.0 * wiggle(ss - 3.0, ks * 2.0 + cc);
      }
    }
    t.ids.push_back(ids);
    t.position.push_back(p);
    t.velocity.push_back(v);
    t.angular_velocity.push_back(w);
  }

  if (o.contacts) {
    t.offsets.push_back(0);
    for (std::size_t j = 0; j < o.contact_frames; ++j) {
      const auto step = static_cast<std::int64_t>(400 * j);
      t.contact_steps.push_back(step);
      t.contact_times.push_back(static_cast<double>(step) * t.dt);
      const std::size_t count = j == 1 ? 0 : o.contacts_per_frame + (j % 3);
      for (std::size_t i = 0; i < count; ++i) {
        // Particles that exist in every frame (slot 2 is emptied), walls in the second column.
        const std::int64_t a = 100 + static_cast<std::int64_t>((i % 2 == 0) ? 0 : 1);
        std::int64_t b;
        switch (i % 4) {
          case 0:
            b = sc::base_wall_id;
            break;
          case 1:
            b = sc::blade_wall_id;
            break;
          case 2:
            b = -3;
            break;
          default:
            b = 100 + static_cast<std::int64_t>(3 + (i % std::max<std::size_t>(1, n - 3)));
            break;
        }
        if (b == a) b = 100 + 4;
        t.pair.push_back(a);
        t.pair.push_back(b);
        const double jj = static_cast<double>(j), ii = static_cast<double>(i);
        for (std::size_t c = 0; c < 3; ++c) {
          const double cc = static_cast<double>(c);
          t.normal_force.push_back(1e-4 * wiggle(jj + cc, ii));
          t.tangential_force.push_back(3e-5 * wiggle(jj - cc, ii + 0.5));
          t.point.push_back(1e-3 * (0.5 + wiggle(ii + cc, jj * 0.3)));
        }
        t.overlap.push_back(1e-8 * wiggle(ii, jj));  // either sign: JKR necks stretch
      }
      t.offsets.push_back(static_cast<std::int64_t>(t.overlap.size()));
    }
  }

  if (o.timeseries) {
    for (std::size_t i = 0; i < o.samples; ++i) {
      const auto step = static_cast<std::int64_t>(25 * i);
      t.sample_steps.push_back(step);
      t.sample_times.push_back(static_cast<double>(step) * t.dt);
      const double ii = static_cast<double>(i);
      for (std::size_t c = 0; c < 3; ++c) {
        const double cc = static_cast<double>(c);
        t.base_force.push_back(1e-3 * wiggle(ii, cc));
        t.blade_force.push_back(2e-3 * wiggle(ii + 0.25, cc));
      }
      t.blade_position.push_back(1e-4 + 5e-3 * static_cast<double>(step) * t.dt);
      t.blade_position.push_back(0.0);
      t.blade_position.push_back(1.2e-4);
    }
  }

  // Config text with newlines, quotes and non-ASCII, as long as asked.
  const std::string line = "[contact]\nsurface_energy = 0.008  # \xce\xb3 \"edem\"\n";
  while (t.config.size() < o.config_bytes) t.config += line;

  // Value breaks live in the truth, so the writer stays one code path.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (o.breaks) {
    case Break::particle_time_order:
      std::swap(t.particle_times[1], t.particle_times[2]);
      break;
    case Break::contact_time_order:
      std::swap(t.contact_times[1], t.contact_times[2]);
      break;
    case Break::timeseries_time_order:
      t.sample_times[5] = t.sample_times[4];
      break;
    case Break::base_force_nan:
      t.base_force[3 * 7 + 2] = nan;
      break;
    case Break::blade_force_inf:
      t.blade_force[3 * 3] = std::numeric_limits<double>::infinity();
      break;
    case Break::contact_force_nan:
      t.normal_force[3 * static_cast<std::size_t>(t.offsets[2])] = nan;
      break;
    case Break::position_nan:
      t.position[1][1] = nan;
      break;
    default:
      break;
  }
  return t;
}

// Writes a Truth incrementally. Frames may be written in any interleaving; the file is
// valid after header() and after every flush().
class Writer {
 public:
  Writer(const std::string& path, const Truth& t) : f_(h5::File::create(path)), t_(t) {}

  void header() {
    const Options& o = t_.options;
    const Break br = o.breaks;
    const std::int64_t version[2] = {1, br == Break::h5md_version ? 0 : 1};
    f_.create_group(sc::h5md);
    f_.write_ints_attribute(sc::h5md, sc::version_attr, version);
    f_.create_group(sc::h5md_author);
    f_.write_string_attribute(sc::h5md_author, sc::name_attr, "synthetic test");
    f_.create_group(sc::h5md_creator);
    f_.write_string_attribute(sc::h5md_creator, sc::name_attr, sc::creator_name);
    f_.write_string_attribute(sc::h5md_creator, sc::version_attr, "test");
    f_.write_int_attribute(sc::h5md_creator, sc::schema_version_attr, sc::schema_version);

    const std::size_t n = o.slots;
    // The particle clock, shared by hard links (H5MD: elements sampled together).
    const std::string pstep = std::string(sc::position) + "/step";
    const std::string ptime = std::string(sc::position) + "/time";
    f_.create_extendible(pstep, h5::Type::int64, {}, t_.options.chunk_rows);
    f_.create_extendible(ptime, h5::Type::float64, {}, t_.options.chunk_rows);
    f_.write_string_attribute(ptime, sc::unit_attr, br == Break::time_unit ? "ms" : sc::unit_s);
    if (br != Break::position_value_missing) {
      value(sc::position, h5::Type::float64, {n, 3},
            br == Break::position_unit ? "mm" : sc::unit_m);
    }
    const h5::Type vtype = o.float32_velocities ? h5::Type::float32 : h5::Type::float64;
    value(sc::velocity, vtype, {n, br == Break::velocity_shape ? 2u : 3u}, sc::unit_m_per_s);
    value(sc::angular_velocity, vtype, {n, 3}, sc::unit_rad_per_s);
    value(sc::id, h5::Type::int64, {n}, nullptr);
    value(sc::box_edges, h5::Type::float64, {3}, sc::unit_m);
    for (const char* e : {sc::velocity, sc::angular_velocity, sc::id, sc::box_edges}) {
      f_.hard_link(pstep, std::string(e) + "/step");
      f_.hard_link(ptime, std::string(e) + "/time");
    }
    f_.write_int_attribute(sc::box, sc::dimension_attr, sc::box_dimension);
    f_.write_strings_attribute(sc::box, sc::boundary_attr,
                               {sc::box_boundary[0], sc::box_boundary[1], sc::box_boundary[2]});
    f_.write_dataset(sc::box_origin, {3}, std::span<const double>(t_.origin));
    f_.write_string_attribute(sc::box_origin, sc::unit_attr, sc::unit_m);
    if (br != Break::radius_missing) {
      f_.write_dataset(sc::radius, {n}, std::span<const double>(t_.radius));
      f_.write_string_attribute(sc::radius, sc::unit_attr, sc::unit_m);
    }
    f_.write_dataset(sc::species, {n}, std::span<const std::int32_t>(t_.species));

    if (o.contacts) {
      f_.create_extendible(sc::contacts_step, h5::Type::int64, {}, t_.options.chunk_rows);
      f_.create_extendible(sc::contacts_time, h5::Type::float64, {}, t_.options.chunk_rows);
      f_.write_string_attribute(sc::contacts_time, sc::unit_attr, sc::unit_s);
      f_.create_extendible(sc::contacts_offset, h5::Type::int64, {}, t_.options.chunk_rows);
      f_.create_extendible(sc::contacts_pair, h5::Type::int64, {2}, t_.options.chunk_rows);
      extendible_with_unit(sc::contacts_normal_force, {3}, sc::unit_N);
      extendible_with_unit(sc::contacts_tangential_force, {3}, sc::unit_N);
      extendible_with_unit(sc::contacts_point, {3}, sc::unit_m);
      if (br != Break::overlap_missing) extendible_with_unit(sc::contacts_overlap, {}, sc::unit_m);
      const std::int64_t zero = 0;
      f_.append(sc::contacts_offset, std::span<const std::int64_t>(&zero, 1));
    }

    if (o.timeseries) {
      f_.create_extendible(sc::timeseries_step, h5::Type::int64, {}, t_.options.chunk_rows);
      f_.create_extendible(sc::timeseries_time, h5::Type::float64, {}, t_.options.chunk_rows);
      f_.write_string_attribute(sc::timeseries_time, sc::unit_attr, sc::unit_s);
      value(sc::base_force, h5::Type::float64, {3}, sc::unit_N);
      value(sc::blade_force, h5::Type::float64, {3},
            br == Break::blade_force_unit ? "kN" : sc::unit_N);
      value(sc::blade_position, h5::Type::float64, {3}, sc::unit_m);
      for (const char* e : {sc::base_force, sc::blade_force, sc::blade_position}) {
        f_.hard_link(sc::timeseries_step, std::string(e) + "/step");
        f_.hard_link(sc::timeseries_time, std::string(e) + "/time");
      }
    }

    if (o.parameters) {
      const char* p = sc::parameters;
      f_.create_group(p);
      namespace pm = sc::param;
      f_.write_double_attribute(p, pm::gap_height, o.gap_height);
      f_.write_double_attribute(p, pm::blade_speed, o.blade_speed);
      f_.write_double_attribute(p, pm::blade_thickness, o.blade_thickness);
      f_.write_double_attribute(p, pm::lift_start_time, std::min(0.001, o.motion_start_time));
      f_.write_double_attribute(p, pm::motion_start_time, o.motion_start_time);
      f_.write_double_attribute(p, pm::blade_start_x, o.blade_start_x);
      f_.write_string_attribute(p, pm::base_type, br == Break::base_type ? "bumpy" : o.base_type.c_str());
      f_.write_double_attribute(p, pm::base_top_z, 0.0);
      f_.write_double_attribute(p, pm::base_roughness_ra, 3.0e-6);
      f_.write_double_attribute(p, pm::layer_x_min, o.layer_x_min);
      f_.write_double_attribute(p, pm::layer_x_max, o.layer_x_max);
      if (o.all_parameters) f_.write_double_attribute(p, pm::d90, o.d90);
      f_.write_double_attribute(p, pm::surface_energy, 0.008);
      f_.write_string_attribute(p, pm::surface_energy_convention, "edem");
      f_.write_double_attribute(p, pm::time_step, t_.dt);
      if (o.all_parameters) f_.write_int_attribute(p, pm::seed, 42);
      f_.write_string_attribute(p, pm::config, t_.config);
      f_.create_group(sc::parameters_walls);
      f_.write_string_attribute(sc::parameters_walls, "-1", sc::base_wall_name);
      f_.write_string_attribute(sc::parameters_walls, "-2", sc::blade_wall_name);
      f_.write_string_attribute(sc::parameters_walls, "-3", "side");
    }
    if (o.observables) f_.create_group(sc::observables);
  }

  void particle_frame(std::size_t k) {
    const Break br = t_.options.breaks;
    one(std::string(sc::position) + "/step", t_.particle_steps[k]);
    one(std::string(sc::position) + "/time", t_.particle_times[k]);
    if (br != Break::position_value_missing) append(sc::position, t_.position[k]);
    if (br == Break::velocity_shape) {
      std::vector<double> v;
      for (std::size_t s = 0; s < t_.options.slots; ++s)
        v.insert(v.end(), {t_.velocity[k][3 * s], t_.velocity[k][3 * s + 1]});
      append(sc::velocity, v);
    } else {
      append(sc::velocity, t_.velocity[k]);
    }
    append(sc::angular_velocity, t_.angular_velocity[k]);
    f_.append(std::string(sc::id) + "/value", std::span<const std::int64_t>(t_.ids[k]));
    append(sc::box_edges, t_.edges);
  }

  void contact_frame(std::size_t j) {
    const Break br = t_.options.breaks;
    one(sc::contacts_step, t_.contact_steps[j]);
    one(sc::contacts_time, t_.contact_times[j]);
    const auto b = static_cast<std::size_t>(t_.offsets[j]),
               e = static_cast<std::size_t>(t_.offsets[j + 1]);
    if (e > b) {
      f_.append(sc::contacts_pair,
                std::span<const std::int64_t>(t_.pair).subspan(2 * b, 2 * (e - b)));
      f_.append(sc::contacts_normal_force,
                std::span<const double>(t_.normal_force).subspan(3 * b, 3 * (e - b)));
      f_.append(sc::contacts_tangential_force,
                std::span<const double>(t_.tangential_force).subspan(3 * b, 3 * (e - b)));
      f_.append(sc::contacts_point, std::span<const double>(t_.point).subspan(3 * b, 3 * (e - b)));
      if (br != Break::overlap_missing) {
        f_.append(sc::contacts_overlap, std::span<const double>(t_.overlap).subspan(b, e - b));
      }
    }
    const bool last = j + 1 == t_.options.contact_frames;
    one(sc::contacts_offset, t_.offsets[j + 1] - ((last && br == Break::contact_offset) ? 1 : 0));
  }

  void sample(std::size_t i) {
    one(sc::timeseries_step, t_.sample_steps[i]);
    one(sc::timeseries_time, t_.sample_times[i]);
    auto row = [&](const std::vector<double>& v) {
      return std::span<const double>(v).subspan(3 * i, 3);
    };
    f_.append(std::string(sc::base_force) + "/value", row(t_.base_force));
    const bool skip = t_.options.breaks == Break::timeseries_short && i + 1 == t_.options.samples;
    if (!skip) f_.append(std::string(sc::blade_force) + "/value", row(t_.blade_force));
    f_.append(std::string(sc::blade_position) + "/value", row(t_.blade_position));
  }

  // Streaming, for dumps too large to hold as a Truth (tests/tools/write_big_dump.cpp):
  // header() from a Truth with no frames, then rows given by the caller.
  void append_particle_frame(std::int64_t step, double time, std::span<const std::int64_t> ids,
                             const std::vector<double>& x, const std::vector<double>& v,
                             const std::vector<double>& w) {
    one(std::string(sc::position) + "/step", step);
    one(std::string(sc::position) + "/time", time);
    append(sc::position, x);
    append(sc::velocity, v);
    append(sc::angular_velocity, w);
    f_.append(std::string(sc::id) + "/value", ids);
    append(sc::box_edges, t_.edges);
  }
  // end_offset: the contact rows written so far, this frame's included.
  void append_contact_frame(std::int64_t step, double time, std::span<const std::int64_t> pair,
                            std::span<const double> normal, std::span<const double> tangential,
                            std::span<const double> point, std::span<const double> overlap,
                            std::int64_t end_offset) {
    one(sc::contacts_step, step);
    one(sc::contacts_time, time);
    if (!overlap.empty()) {
      f_.append(sc::contacts_pair, pair);
      f_.append(sc::contacts_normal_force, normal);
      f_.append(sc::contacts_tangential_force, tangential);
      f_.append(sc::contacts_point, point);
      f_.append(sc::contacts_overlap, overlap);
    }
    one(sc::contacts_offset, end_offset);
  }
  void append_samples(std::span<const std::int64_t> steps, std::span<const double> times,
                      std::span<const double> base, std::span<const double> blade,
                      std::span<const double> blade_position) {
    f_.append(sc::timeseries_step, steps);
    f_.append(sc::timeseries_time, times);
    f_.append(std::string(sc::base_force) + "/value", base);
    f_.append(std::string(sc::blade_force) + "/value", blade);
    f_.append(std::string(sc::blade_position) + "/value", blade_position);
  }

  void flush() { f_.flush(); }
  void close() { f_.close(); }

  // Everything, interleaved in time order like a run, flushing after each particle frame.
  void write_all() {
    header();
    const Options& o = t_.options;
    std::size_t j = 0, i = 0;
    for (std::size_t k = 0; k < o.particle_frames; ++k) {
      const std::int64_t until = t_.particle_steps[k];
      for (; o.timeseries && i < o.samples && t_.sample_steps[i] <= until; ++i) sample(i);
      for (; o.contacts && j < o.contact_frames && t_.contact_steps[j] <= until; ++j)
        contact_frame(j);
      particle_frame(k);
      flush();
    }
    for (; o.timeseries && i < o.samples; ++i) sample(i);
    for (; o.contacts && j < o.contact_frames; ++j) contact_frame(j);
    close();
  }

 private:
  h5::File f_;
  const Truth& t_;

  void value(const char* element, h5::Type type, const h5::Shape& row, const char* unit) {
    const std::string v = std::string(element) + "/value";
    f_.create_extendible(v, type, row, t_.options.chunk_rows);
    if (unit != nullptr) f_.write_string_attribute(v, sc::unit_attr, unit);
  }
  void extendible_with_unit(const char* path, const h5::Shape& row, const char* unit) {
    f_.create_extendible(path, h5::Type::float64, row, t_.options.chunk_rows);
    f_.write_string_attribute(path, sc::unit_attr, unit);
  }
  void append(const char* element, const std::vector<double>& row) {
    f_.append(std::string(element) + "/value", std::span<const double>(row));
  }
  void one(const std::string& path, std::int64_t v) {
    f_.append(path, std::span<const std::int64_t>(&v, 1));
  }
  void one(const std::string& path, double v) { f_.append(path, std::span<const double>(&v, 1)); }
};

// Writes the dump of `o` to path; returns what it holds.
inline Truth write_synthetic(const std::string& path, const Options& o = {}) {
  Truth t = make_truth(o);
  Writer w(path, t);
  w.write_all();
  return t;
}

}  // namespace jam::testdump
