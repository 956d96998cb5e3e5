#pragma once
// Reads a dump (docs/dump-schema.md, v1) for the analyses: std types and the plain
// network::ContactFrame only, so the analyses never see HDF5 and read dumps of any code
// that writes the schema.
//
// open_dump checks the whole layout first (sim/schema/schema_check.hpp: paths, shapes,
// element types, units, monotonic times, contact offsets) and keeps the small index arrays
// (times, steps, offsets, radius, box) in memory; frames are read on demand, each with one
// hyperslab read per dataset, and checked for NaN/Inf as they are read. Every problem is a
// jam::IoError "<file>: <dataset>: expected <...>, got <...>".
//
// A file without an optional group (/contacts, /timeseries, /parameters, /observables)
// opens; notes() says which analyses that rules out.
//
// Not thread-safe (serial HDF5 is not): one Dump per thread.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/network/contact_frame.hpp"
#include "sim/schema/errors.hpp"  // jam::IoError, what every problem is thrown as

namespace jam::dump {

using Vec3 = network::Vec3;

// Which optional groups the dump has.
struct Presence {
  bool contacts = false;
  bool timeseries = false;
  bool parameters = false;
  bool observables = false;
};

// One particle snapshot: the occupied slots only (id != -1), in slot order.
struct ParticleFrame {
  std::size_t index = 0;  // k, the frame's row in /particles/grains/*
  std::int64_t step = 0;
  double time = 0.0;  // [s]
  std::vector<std::size_t> slot;
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;          // [m]
  std::vector<Vec3> velocity;          // [m s-1]
  std::vector<Vec3> angular_velocity;  // [rad s-1]
  std::vector<double> radius;          // [m]
  std::vector<std::int64_t> species;
  Vec3 box_edges{};   // [m] domain lengths x, y, z at this frame (the nearest box row)
  Vec3 box_origin{};  // [m] lower corner
  Vec3 period{};      // [m] box edge along periodic axes (y), 0 elsewhere

  std::size_t size() const { return id.size(); }
};

// The high-rate wall signals, all on one clock.
struct Timeseries {
  std::vector<std::int64_t> step;
  std::vector<double> time;          // [s]
  std::vector<Vec3> base_force;      // [N] particles on the base
  std::vector<Vec3> blade_force;     // [N] particles on the blade
  std::vector<Vec3> blade_position;  // [m] (x of the front face, 0, z of the bottom face)

  std::size_t size() const { return time.size(); }
};

// /parameters, SI. Empty where the dump lacks the attribute (notes() lists those).
struct Parameters {
  std::optional<double> gap_height;         // [m]
  std::optional<double> blade_speed;        // [m s-1]
  std::optional<double> blade_thickness;    // [m]
  std::optional<double> lift_start_time;    // [s] the blade starts rising
  std::optional<double> motion_start_time;  // [s] it starts moving along x
  std::optional<double> blade_start_x;      // [m] its front face then
  std::optional<std::string> base_type;     // "rough" | "smooth"
  std::optional<double> base_top_z;         // [m]
  std::optional<double> base_roughness_ra;  // [m]
  std::optional<double> layer_x_min;        // [m] the base region the layer is judged on
  std::optional<double> layer_x_max;        // [m]
  std::optional<double> d90;                // [m]
  std::optional<double> surface_energy;     // [J m-2]
  std::optional<std::string> surface_energy_convention;
  std::optional<double> time_step;  // [s]
  std::optional<std::int64_t> seed;
  std::optional<std::string> config;  // the full input text
  // Wall id -> name. Always holds -1 "base" and -2 "blade" (the schema fixes them).
  std::map<std::int64_t, std::string> walls;
};

class Dump {
 public:
  Dump(Dump&&) noexcept;
  Dump& operator=(Dump&&) noexcept;
  ~Dump();

  const std::string& path() const;
  const Presence& has() const;
  // What was skipped or approximated and why ("no /contacts group: ...").
  const std::vector<std::string>& notes() const;
  const Parameters& parameters() const;

  // ---------------------------------------------------------- particles
  std::size_t slot_count() const;  // N
  std::size_t particle_frame_count() const;
  const std::vector<double>& particle_times() const;  // [s]
  const std::vector<std::int64_t>& particle_steps() const;
  // Throws std::out_of_range for k >= particle_frame_count().
  ParticleFrame read_particle_frame(std::size_t k) const;
  // The frame whose time is nearest t (the earlier one on a tie); needs a frame.
  std::size_t nearest_particle_frame(double t) const;

  // ---------------------------------------------------------- contacts
  std::size_t contact_frame_count() const;           // 0 without /contacts
  const std::vector<double>& contact_times() const;  // [s]
  const std::vector<std::int64_t>& contact_steps() const;
  std::size_t contact_count(std::size_t k) const;
  // Frame k with the particle table of the particle frame nearest in time (the same
  // step when the writer saved both together; notes() says when they differ) and the
  // period of the periodic y axis from the box.
  network::ContactFrame read_contact_frame(std::size_t k) const;
  // Frames first .. first+count-1 in one read per dataset: for sweeping many frames.
  std::vector<network::ContactFrame> read_contact_frames(std::size_t first,
                                                         std::size_t count) const;
  // The particle frame read_contact_frame(k) takes its particle table from.
  std::size_t particle_frame_for_contact_frame(std::size_t k) const;

  // ---------------------------------------------------------- timeseries
  // The whole signal set in one read per dataset; checks every value is finite. Throws
  // IoError when the dump has no /timeseries.
  Timeseries read_timeseries() const;

  struct Impl;

 private:
  explicit Dump(std::unique_ptr<Impl> impl);
  friend Dump open_dump(const std::string& path);
  std::unique_ptr<Impl> impl_;
};

// Opens and checks a dump; throws jam::IoError for a file that is missing, not HDF5,
// truncated, or off the schema (every problem found, the first on the first line).
Dump open_dump(const std::string& path);

}  // namespace jam::dump
