#include "sim/output/dump_writer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <span>
#include <unordered_map>
#include <vector>

#include "sim/output/checkpoint.hpp"
#include "sim/output/run_profile.hpp"
#include "sim/schema/errors.hpp"
#include "sim/core/integrate.hpp"
#include "sim/scene/psd.hpp"
#include "sim/schema/dump_layout.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/schema.hpp"
#include "sim/output/xdmf.hpp"

namespace jam {

namespace sc = jam::schema;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Signals are many and cheap: they wait in memory, but never longer than this much wall
// time, so a live or killed run's file is at most this stale.
constexpr double kSignalFlushPeriod = 0.05;  // [s]
using sc::kSmallRowChunk;
// The contact region's floor below the base top: contacts of particles resting on the
// rough base's caps lie a little below the cap tops.
constexpr double kRegionFloorBelowBase = 1e-4;  // [m]

using sc::step_of;
using sc::time_of;
using sc::value_of;

const std::string k_region_limited = std::string(sc::contacts) + "/region_limited";  // int32 [C]
const std::string k_region = std::string(sc::contacts) + "/region";                  // float64 [C,4] m
// Why each contact frame was written (CaptureCode), in dumps of runs with capture on.
const std::string k_capture = std::string(sc::contacts) + "/capture";                // int32 [C]

// The index of the wall called `name` (a scene's WallSpec or a World's Wall), -1 if none.
template <class WallList>
int wall_named(const WallList& walls, const char* name) {
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k].name == name) return static_cast<int>(k);
  return -1;
}

// The datasets that grow, grouped by what counts their rows.
const std::vector<std::string>& particle_row_datasets() {
  static const std::vector<std::string> v{step_of(sc::position),     time_of(sc::position),
                                          value_of(sc::position),    value_of(sc::velocity),
                                          value_of(sc::angular_velocity), value_of(sc::id),
                                          value_of(sc::box_edges)};
  return v;
}
const std::vector<std::string>& contact_frame_datasets() {
  static const std::vector<std::string> v{sc::contacts_step, sc::contacts_time, k_region_limited, k_region};
  return v;
}
const std::vector<std::string>& contact_row_datasets() {
  static const std::vector<std::string> v{sc::contacts_pair, sc::contacts_normal_force,
                                          sc::contacts_tangential_force, sc::contacts_point,
                                          sc::contacts_overlap};
  return v;
}
const std::vector<std::string>& sample_datasets() {
  static const std::vector<std::string> v{sc::timeseries_step, sc::timeseries_time, value_of(sc::base_force),
                                          value_of(sc::blade_force), value_of(sc::blade_position)};
  return v;
}

std::unordered_map<std::int64_t, std::size_t> slots_of(const Scene& scene, const std::string& path) {
  std::unordered_map<std::int64_t, std::size_t> m;
  for (std::size_t k = 0; k < scene.particles.size(); ++k) {
    const std::int64_t id = scene.particles[k].id >= 0 ? scene.particles[k].id : static_cast<std::int64_t>(k);
    if (!m.emplace(id, k).second)
      throw IoError(path + ": expected unique particle ids in the scene, got id " + std::to_string(id) + " twice");
  }
  return m;
}

}  // namespace

// ------------------------------------------------------------------ meta, counts

DumpMeta spreading_dump_meta(const SpreadingCase& c) {
  const SpreadingLayout l = spreading_layout(c);
  DumpMeta m;
  m.gap_height = c.gap_height;
  m.blade_speed = c.blade_speed;
  m.blade_thickness = c.blade_thickness;
  m.lift_start_time = l.lift_start_time;
  m.motion_start_time = l.motion_start_time;
  m.blade_start_x = l.blade_start_x;
  m.layer_x_min = l.layer_x_min;
  m.layer_x_max = l.layer_x_max;
  return m;
}

std::map<std::string, std::int64_t> dump_counters(const DumpCounts& c) {
  return {{"dump_particle_frames", c.particle_frames},
          {"dump_contact_frames", c.contact_frames},
          {"dump_contact_rows", c.contact_rows},
          {"dump_samples", c.samples}};
}

DumpCounts dump_counts_from(const std::map<std::string, std::int64_t>& m, const std::string& source) {
  const auto get = [&](const char* key) {
    const auto it = m.find(key);
    if (it == m.end()) throw IoError(source + ": expected the dump's row counts (" + key + "), got none");
    return it->second;
  };
  DumpCounts c;
  c.particle_frames = get("dump_particle_frames");
  c.contact_frames = get("dump_contact_frames");
  c.contact_rows = get("dump_contact_rows");
  c.samples = get("dump_samples");
  return c;
}

// ------------------------------------------------------------------ the writer's state

struct DumpWriter::State {
  h5::File file;
  std::string path, xdmf_path, xdmf2_path;
  std::size_t slots = 0;
  std::unordered_map<std::int64_t, std::size_t> slot_of;
  Vec3 box_lower = Vec3::Zero(), box_upper = Vec3::Zero();
  int base_wall = -1, blade_wall = -1;  // indices into World::walls (scene order)
  bool signals = false;
  bool capture = false;  // /contacts/capture exists: every frame says why it was written
  DumpCounts counts;  // on file (signals: appended, not buffered)
  std::int64_t last_particle_step = -1;
  std::vector<double> frame_times;  // for the sidecar

  // Buffered wall signals.
  std::vector<std::int64_t> sig_step;
  std::vector<double> sig_time, sig_base, sig_blade, sig_blade_pos;
  Clock::time_point last_flush = Clock::now();
  double write_seconds = 0.0;

  explicit State(h5::File f) : file(std::move(f)) {}

  void sidecar() {
    XdmfFrames x;
    x.h5_file = std::filesystem::path(path).filename().string();
    x.slots = slots;
    x.times = frame_times;
    write_xdmf(xdmf_path, x, XdmfForm::xdmf3_pipe);
    write_xdmf(xdmf2_path, x, XdmfForm::xdmf2_hyperslab);
  }

  void append_signals() {
    if (sig_step.empty()) return;
    file.append(sc::timeseries_step, std::span<const std::int64_t>(sig_step));
    file.append(sc::timeseries_time, std::span<const double>(sig_time));
    file.append(value_of(sc::base_force), std::span<const double>(sig_base));
    file.append(value_of(sc::blade_force), std::span<const double>(sig_blade));
    file.append(value_of(sc::blade_position), std::span<const double>(sig_blade_pos));
    counts.samples += static_cast<std::int64_t>(sig_step.size());
    sig_step.clear();
    sig_time.clear();
    sig_base.clear();
    sig_blade.clear();
    sig_blade_pos.clear();
  }

  // Bytes the file grew by between two flushes, at most: what the next period needs.
  std::uint64_t end_at_flush = 0, largest_growth = 0;

  void flush() {
    append_signals();
    file.flush();
    last_flush = Clock::now();
    // Twice the largest growth seen, 1 MiB at least: a disk that cannot take the next
    // frames refuses them here, with the file as just flushed, not halfway through a write.
    const std::uint64_t need = std::max<std::uint64_t>(std::uint64_t{1} << 20, 2 * largest_growth);
    const std::uint64_t end = file.reserve_after_end(need);
    if (end_at_flush > 0 && end > end_at_flush) largest_growth = std::max(largest_growth, end - end_at_flush);
    end_at_flush = end;
  }
};

namespace {

// Adds to the writer's write time however the call leaves (an error included).
struct Timed {
  double& total;
  Clock::time_point t0 = Clock::now();
  ~Timed() { total += seconds_since(t0); }
};

void write_parameters(h5::File& f, const Scene& scene, const World& world, const DumpMeta& meta) {
  namespace pm = sc::param;
  const char* p = sc::parameters;
  f.create_group(p);
  const auto opt = [&](const char* key, const std::optional<double>& v) {
    if (v) f.write_double_attribute(p, key, *v);
  };
  opt(pm::gap_height, meta.gap_height);
  opt(pm::blade_speed, meta.blade_speed);
  opt(pm::blade_thickness, meta.blade_thickness);
  opt(pm::lift_start_time, meta.lift_start_time);
  opt(pm::motion_start_time, meta.motion_start_time);
  opt(pm::blade_start_x, meta.blade_start_x);
  opt(pm::layer_x_min, meta.layer_x_min);
  opt(pm::layer_x_max, meta.layer_x_max);

  // The base: a rough plane (caps) or a smooth plane facing +z; another kind of wall named
  // "base" has no base_type in the schema's terms, so those keys stay out.
  const int b = wall_named(scene.walls, sc::base_wall_name);
  if (b >= 0) {
    const WallSpec& base = scene.walls[static_cast<std::size_t>(b)];
    if (base.kind == WallKind::rough_plane) {
      f.write_string_attribute(p, pm::base_type, sc::base_type_rough);
      f.write_double_attribute(p, pm::base_top_z, world.rough.top_z);
      f.write_double_attribute(p, pm::base_roughness_ra, world.rough.ra);  // as built and measured
    } else if (base.kind == WallKind::plane && base.normal.normalized().isApprox(Vec3(0, 0, 1))) {
      f.write_string_attribute(p, pm::base_type, sc::base_type_smooth);
      f.write_double_attribute(p, pm::base_top_z, base.point.z());
      f.write_double_attribute(p, pm::base_roughness_ra, 0.0);
    }
  }
  if (!scene.particles.empty()) {
    std::vector<double> d;
    d.reserve(scene.particles.size());
    for (const auto& ps : scene.particles) d.push_back(2.0 * ps.radius);
    f.write_double_attribute(p, pm::d90, number_percentile(d, 0.9));  // number-based, initial particles
  }
  f.write_double_attribute(p, pm::surface_energy, scene.default_interaction.surface_energy);
  f.write_string_attribute(p, pm::surface_energy_convention,
                           scene.contact.adhesion_convention == AdhesionConvention::edem ? "edem"
                                                                                          : "work_of_adhesion");
  f.write_double_attribute(p, pm::time_step, world.dt);
  f.write_int_attribute(p, pm::seed, static_cast<std::int64_t>(scene.run.seed));
  f.write_string_attribute(p, pm::config, scene.source_text);

  f.create_group(sc::parameters_walls);
  for (std::size_t k = 0; k < world.walls.size(); ++k) {
    const std::string name = world.walls[k].name.empty() ? "wall " + std::to_string(k) : world.walls[k].name;
    f.write_string_attribute(sc::parameters_walls, std::to_string(wall_dump_id(world, k)), name);
  }
}

}  // namespace

// ------------------------------------------------------------------ create / resume

DumpWriter::DumpWriter(std::unique_ptr<State> s) : s_(std::move(s)) {}
DumpWriter::DumpWriter(DumpWriter&&) noexcept = default;
DumpWriter& DumpWriter::operator=(DumpWriter&&) noexcept = default;
DumpWriter::~DumpWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports
  }
}

// What create and resume both take from the scene: paths, slots, box, walls.
void describe_scene(DumpWriter::State& s, const std::string& path, const Scene& scene) {
  s.path = path;
  s.xdmf_path = xdmf_path_for(path);
  s.xdmf2_path = xdmf2_path_for(path);
  s.slots = scene.particles.size();
  s.slot_of = slots_of(scene, path);
  s.box_lower = scene.domain.lower;
  s.box_upper = scene.domain.upper;
  s.base_wall = wall_named(scene.walls, sc::base_wall_name);
  s.blade_wall = wall_named(scene.walls, sc::blade_wall_name);
}

DumpWriter DumpWriter::create(const std::string& path, const Scene& scene, const World& world, const DumpMeta& meta) {
  auto st = std::make_unique<State>(h5::File::create(path));
  Timed timed{st->write_seconds};
  State& s = *st;
  h5::File& f = s.file;
  describe_scene(s, path, scene);
  s.signals = s.base_wall >= 0 && s.blade_wall >= 0;

  sc::write_h5md_header(f, meta.author);

  // /particles/grains: one clock (position's) linked into every element sampled with it.
  const std::size_t n = s.slots;
  std::vector<double> radius(n);
  std::vector<std::int32_t> species(n);
  for (std::size_t k = 0; k < n; ++k) {
    radius[k] = scene.particles[k].radius;
    species[k] = material_index(scene, scene.particles[k].material);
  }
  sc::create_grains(f, {sc::box_boundary, {s.box_lower.x(), s.box_lower.y(), s.box_lower.z()}, radius, species});

  // /contacts: CSR by frame, plus which frames are limited to the blade-edge region.
  sc::create_contacts(f);
  f.create_extendible(k_region_limited, h5::Type::int32, {}, kSmallRowChunk);
  sc::create_with_unit(f, k_region, {4}, sc::unit_m);

  // /timeseries: only with both walls the signals are about.
  if (s.signals) sc::create_timeseries(f);

  write_parameters(f, scene, world, meta);
  if (scene.capture.enabled()) {
    s.capture = true;
    f.create_extendible(k_capture, h5::Type::int32, {}, kSmallRowChunk);
    const char* p = sc::parameters;
    f.write_double_attribute(p, "capture_interval", scene.capture.interval);
    f.write_double_attribute(p, "capture_sigmas", scene.capture.sigmas);
    f.write_double_attribute(p, "capture_off_sigmas", scene.capture.off_sigmas);
    f.write_double_attribute(p, "capture_pre", scene.capture.pre);
    f.write_double_attribute(p, "capture_post", scene.capture.post);
    f.write_double_attribute(p, "capture_baseline_span", scene.capture.baseline_span);
  }
  s.flush();
  s.sidecar();
  return DumpWriter(std::move(st));
}

DumpWriter DumpWriter::resume(const std::string& path, const Scene& scene, const DumpCounts& want) {
  auto st = std::make_unique<State>(h5::File::open(path, h5::Mode::read_write));
  Timed timed{st->write_seconds};
  State& s = *st;
  h5::File& f = s.file;
  describe_scene(s, path, scene);
  s.signals = s.base_wall >= 0 && s.blade_wall >= 0 && f.exists(sc::timeseries);

  const auto slots = f.shape(sc::radius);
  if (slots.size() != 1 || slots[0] != s.slots)
    throw IoError(path + ": " + sc::radius + ": expected " + std::to_string(s.slots) +
                  " slots (the scene's particles), got shape " + h5::shape_text(slots));
  const auto cut = [&](const std::vector<std::string>& datasets, std::int64_t rows) {
    for (const auto& d : datasets) {
      const std::size_t have = f.shape(d).at(0);
      if (static_cast<std::int64_t>(have) < rows)
        throw IoError(path + ": " + d + ": expected at least " + std::to_string(rows) +
                      " rows (as many as the checkpoint wrote), got " + std::to_string(have) +
                      "; the dump and its checkpoint are not of the same run");
      f.truncate(d, static_cast<std::size_t>(rows));
    }
  };
  cut(particle_row_datasets(), want.particle_frames);
  cut(contact_frame_datasets(), want.contact_frames);
  s.capture = f.exists(k_capture);
  if (s.capture) cut({k_capture}, want.contact_frames);
  cut({sc::contacts_offset}, want.contact_frames + 1);
  cut(contact_row_datasets(), want.contact_rows);
  if (s.signals) cut(sample_datasets(), want.samples);
  const auto last_offset = f.read_ints(sc::contacts_offset, static_cast<std::size_t>(want.contact_frames), 1);
  if (last_offset.front() != want.contact_rows)
    throw IoError(path + ": " + sc::contacts_offset + ": expected offset[" + std::to_string(want.contact_frames) +
                  "] = " + std::to_string(want.contact_rows) + " (the checkpoint's contact rows), got " +
                  std::to_string(last_offset.front()));
  s.counts = want;
  if (!s.signals) s.counts.samples = 0;
  s.frame_times = f.read_doubles(time_of(sc::position));
  if (!s.frame_times.empty())
    s.last_particle_step = f.read_ints(step_of(sc::position), s.frame_times.size() - 1, 1).front();
  s.flush();
  s.sidecar();
  return DumpWriter(std::move(st));
}

// ------------------------------------------------------------------ frames

void DumpWriter::write_particle_frame(const World& world) {
  State& s = live();
  Timed timed{s.write_seconds};
  const std::size_t n = s.slots;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x(3 * n, nan), v(3 * n, nan), om(3 * n, nan);
  std::vector<std::int64_t> id(n, sc::empty_slot_id);
  for (std::size_t i = 0; i < world.p.size(); ++i) {
    const auto it = s.slot_of.find(world.p.id[i]);
    if (it == s.slot_of.end())
      throw IoError(s.path + ": expected particle ids of the initial scene, got id " + std::to_string(world.p.id[i]));
    const std::size_t k = it->second;
    for (int c = 0; c < 3; ++c) {
      x[3 * k + c] = world.p.x[i][c];
      v[3 * k + c] = world.p.v[i][c];
      om[3 * k + c] = world.p.omega[i][c];
    }
    id[k] = world.p.id[i];
  }
  h5::File& f = s.file;
  f.append(step_of(sc::position), std::span<const std::int64_t>(&world.step, 1));
  f.append(time_of(sc::position), std::span<const double>(&world.time, 1));
  f.append(value_of(sc::position), std::span<const double>(x));
  f.append(value_of(sc::velocity), std::span<const double>(v));
  f.append(value_of(sc::angular_velocity), std::span<const double>(om));
  f.append(value_of(sc::id), std::span<const std::int64_t>(id));
  const Vec3 edges = s.box_upper - s.box_lower;
  const double e[3] = {edges.x(), edges.y(), edges.z()};
  f.append(value_of(sc::box_edges), std::span<const double>(e));
  ++s.counts.particle_frames;
  s.last_particle_step = world.step;
  s.frame_times.push_back(world.time);
  s.flush();
  s.sidecar();  // after the flush: the sidecar never names a frame the file lacks
}

void DumpWriter::write_contact_frame(const World& world, const std::optional<XzRegion>& region) {
  std::vector<ContactRecord> rows;
  {
    Timed timed{live().write_seconds};  // the writer's time has always included collecting
    rows = collect_contacts(world, region);
  }
  write_contact_records(world.step, world.time, rows, region, CaptureCode::scheduled);
  State& s = live();
  Timed timed{s.write_seconds};
  s.flush();
}

void DumpWriter::write_contact_records(std::int64_t step, double time, const std::vector<ContactRecord>& rows,
                                       const std::optional<XzRegion>& region, CaptureCode why) {
  State& s = live();
  Timed timed{s.write_seconds};
  h5::File& f = s.file;
  const std::int32_t limited = region ? 1 : 0;
  const double bounds[4] = {region ? region->x_min : s.box_lower.x(), region ? region->x_max : s.box_upper.x(),
                            region ? region->z_min : s.box_lower.z(), region ? region->z_max : s.box_upper.z()};
  f.append(sc::contacts_step, std::span<const std::int64_t>(&step, 1));
  f.append(sc::contacts_time, std::span<const double>(&time, 1));
  f.append(k_region_limited, std::span<const std::int32_t>(&limited, 1));
  f.append(k_region, std::span<const double>(bounds));
  if (s.capture) {
    const auto code = static_cast<std::int32_t>(why);
    f.append(k_capture, std::span<const std::int32_t>(&code, 1));
  }
  if (!rows.empty()) {
    const std::size_t m = rows.size();
    std::vector<std::int64_t> pair(2 * m);
    std::vector<double> fn(3 * m), ft(3 * m), pt(3 * m), ov(m);
    for (std::size_t r = 0; r < m; ++r) {
      pair[2 * r] = rows[r].id_a;
      pair[2 * r + 1] = rows[r].id_b;
      for (int c = 0; c < 3; ++c) {
        fn[3 * r + c] = rows[r].normal_force[c];
        ft[3 * r + c] = rows[r].tangential_force[c];
        pt[3 * r + c] = rows[r].point[c];
      }
      ov[r] = rows[r].overlap;
    }
    f.append(sc::contacts_pair, std::span<const std::int64_t>(pair));
    f.append(sc::contacts_normal_force, std::span<const double>(fn));
    f.append(sc::contacts_tangential_force, std::span<const double>(ft));
    f.append(sc::contacts_point, std::span<const double>(pt));
    f.append(sc::contacts_overlap, std::span<const double>(ov));
  }
  s.counts.contact_rows += static_cast<std::int64_t>(rows.size());
  f.append(sc::contacts_offset, std::span<const std::int64_t>(&s.counts.contact_rows, 1));
  ++s.counts.contact_frames;
}

void DumpWriter::write_signals(const World& world) {
  State& s = live();
  if (!s.signals) return;
  Timed timed{s.write_seconds};
  const Wall& base = world.walls.at(static_cast<std::size_t>(s.base_wall));
  const Wall& blade = world.walls.at(static_cast<std::size_t>(s.blade_wall));
  s.sig_step.push_back(world.step);
  s.sig_time.push_back(world.time);
  s.sig_base.insert(s.sig_base.end(), {base.force.x(), base.force.y(), base.force.z()});
  s.sig_blade.insert(s.sig_blade.end(), {blade.force.x(), blade.force.y(), blade.force.z()});
  s.sig_blade_pos.insert(s.sig_blade_pos.end(), {blade.upper().x(), 0.0, blade.lower().z()});
  if (seconds_since(s.last_flush) >= kSignalFlushPeriod) s.flush();
}

void DumpWriter::flush() {
  State& s = live();
  Timed timed{s.write_seconds};
  s.flush();
}

void DumpWriter::close() {
  if (!s_) return;
  std::unique_ptr<State> s = std::move(s_);
  s->append_signals();
  s->file.close();
}

DumpWriter::State& DumpWriter::live() const {
  if (!s_) throw IoError("DumpWriter used after close() or a move");
  return *s_;
}

DumpCounts DumpWriter::counts() const {
  DumpCounts c = live().counts;
  c.samples += static_cast<std::int64_t>(live().sig_step.size());
  return c;
}
std::int64_t DumpWriter::last_particle_step() const { return live().last_particle_step; }
bool DumpWriter::has_signals() const { return live().signals; }
const std::string& DumpWriter::path() const { return live().path; }
const std::string& DumpWriter::xdmf_path() const { return live().xdmf_path; }
double DumpWriter::write_seconds() const { return live().write_seconds; }

// ------------------------------------------------------------------ schedule

namespace {
std::int64_t steps_of(double interval, double dt) {
  return interval > 0.0 ? std::max<std::int64_t>(1, std::llround(interval / dt)) : 0;
}
bool on(std::int64_t step, std::int64_t every) { return every > 0 && step % every == 0; }
}  // namespace

bool DumpSchedule::particle_frame_due(std::int64_t step) const {
  return step == end_step || (particle_every > 0 ? step % particle_every == 0 : step == 0);
}
bool DumpSchedule::full_contact_frame_due(std::int64_t step) const {
  const bool contacts = contact_every > 0 || full_contact_every > 0;
  return contacts && (step == end_step || on(step, full_contact_every));
}
bool DumpSchedule::limited_contact_frame_due(std::int64_t step) const {
  return on(step, contact_every) && !full_contact_frame_due(step);
}
bool DumpSchedule::signals_due(std::int64_t step) const {
  return signal_every > 0 && (step == end_step || step % signal_every == 0);
}

DumpSchedule spreading_schedule(const SpreadingCase& c, double dt) {
  DumpSchedule s;
  s.end_step = std::llround(spreading_layout(c).end_time / dt);
  s.particle_every = steps_of(c.frame_interval, dt);
  s.contact_every = steps_of(c.contact_interval, dt);
  s.full_contact_every = steps_of(c.full_contact_interval, dt);
  s.signal_every = steps_of(c.signal_interval, dt);
  s.contact_region = c.contact_region;
  s.base_top_z = 0.0;  // build_spreading_scene puts the base top at z = 0
  s.capture = capture_settings(c);
  return s;
}

DumpSchedule scene_schedule(const Scene& scene, double dt) {
  DumpSchedule s;
  s.end_step = std::llround(scene.run.duration / dt);
  s.particle_every = steps_of(scene.run.output_interval, dt);
  // Without an interval, contacts and signals at the start and the end, like the frames.
  const std::int64_t every = s.particle_every > 0 ? s.particle_every : s.end_step;
  s.full_contact_every = every;
  s.signal_every = every;
  for (const auto& ws : scene.walls)
    if (ws.name == sc::base_wall_name)
      s.base_top_z = ws.kind == WallKind::rough_plane ? ws.top_z : ws.point.z();
  s.capture = scene.capture;
  return s;
}

std::optional<XzRegion> blade_edge_region(const World& world, const DumpSchedule& schedule) {
  for (const Wall& wall : world.walls) {
    if (wall.name != sc::blade_wall_name) continue;
    const double h = schedule.contact_region;
    return XzRegion{wall.lower().x() - h, wall.upper().x() + h, schedule.base_top_z - kRegionFloorBelowBase,
                    wall.lower().z() + h};
  }
  return std::nullopt;
}

bool write_due_outputs(DumpWriter& dump, const World& world, const DumpSchedule& schedule, ContactCapture* capture) {
  const std::int64_t step = world.step;
  if (schedule.signals_due(step)) dump.write_signals(world);
  // The scheduled contact frame, with its region (none: a full frame). Without a blade there
  // is no edge to limit to: a limited frame is then a full one.
  std::optional<std::optional<XzRegion>> frame;
  if (schedule.full_contact_frame_due(step)) {
    frame.emplace(std::nullopt);
  } else if (schedule.limited_contact_frame_due(step)) {
    frame.emplace(blade_edge_region(world, schedule));
  }
  if (capture) {
    const bool sample = capture->sample_due(step);
    if (sample || frame) {
      const int b = wall_named(world.walls, sc::base_wall_name);
      // The push of the particles on the base, positive under load (the detector's signal):
      // the wall's force points down then.
      const double push = b >= 0 ? -world.walls[static_cast<std::size_t>(b)].force.z() : 0.0;
      capture->on_step(dump, world, push, sample, frame, blade_edge_region(world, schedule));
    }
    if (step == schedule.end_step) capture->drain(dump);
  } else if (frame) {
    dump.write_contact_frame(world, *frame);
  }
  if (!schedule.particle_frame_due(step)) return false;
  dump.write_particle_frame(world);
  return true;
}

// ------------------------------------------------------------------ the run loop

DumpRunResult run_with_dump(World& world, DumpWriter& dump, const DumpSchedule& schedule, const DumpRunOptions& o) {
  DumpRunResult res;
  const auto t0 = Clock::now();
  std::optional<ContactCapture> capture;
  if (schedule.capture.enabled()) {
    capture.emplace(schedule.capture, world.dt);
    if (o.resumed) capture->restore(*o.resumed, o.resumed_from);
  }
  if (o.profile) {
    if (o.resumed) o.profile->restore(*o.resumed, o.resumed_from);
    o.profile->start(0.0);
    o.profile->sample(world, 0.0);
  }
  std::int64_t checkpointed = -1;
  const auto checkpoint = [&] {
    if (o.checkpoint_path.empty()) return;
    dump.flush();  // the counts saved must be on disk
    const auto c0 = Clock::now();
    CheckpointTags tags{dump_counters(dump.counts()), o.fingerprint, {}, {}};
    if (capture) capture->save(tags);
    if (o.profile) {
      o.profile->sample(world, seconds_since(t0));
      o.profile->save(tags);
    }
    save_checkpoint(o.checkpoint_path, world, tags);
    res.checkpoint_seconds += seconds_since(c0);
    ++res.checkpoints;
    checkpointed = world.step;
  };
  const auto outputs = [&] {
    if (!write_due_outputs(dump, world, schedule, capture ? &*capture : nullptr)) return false;
    if (o.on_particle_frame) o.on_particle_frame(world);
    checkpoint();
    return true;
  };
  // A resumed dump already holds the outputs of the checkpoint's step.
  if (dump.counts().particle_frames == 0) outputs();
  StepLoop loop;
  loop.stop = o.stop;
  loop.after_step = [&](const World& ww) {
    if (o.profile) o.profile->after_step(ww, seconds_since(t0));
    return outputs() && o.finished && o.finished(ww);
  };
  loop.on_progress = o.on_progress;
  loop.progress_period = o.progress_period;
  const StepLoopResult steps = run_steps(world, schedule.end_step, loop);
  res.stats = steps.stats;
  res.stopped = steps.stopped;
  res.finished_early = steps.finished_early;
  if (res.stopped) {
    dump.flush();
    if (checkpointed != world.step) checkpoint();
    // The frames held back, after the checkpoint (which keeps them for a resume): the stopped
    // dump is whole up to here.
    if (capture) capture->drain(dump);
    // Off the schedule, so after the checkpoint: a resume drops it again.
    if (dump.last_particle_step() != world.step) {
      dump.write_particle_frame(world);
      if (o.on_particle_frame) o.on_particle_frame(world);
    }
  }
  if (res.finished_early && capture) capture->drain(dump);
  if (capture) res.capture = capture->counts();
  dump.flush();
  res.stats.wall_seconds = seconds_since(t0);  // the final flush and checkpoint included
  if (o.profile) o.profile->finish(world, res.stats.wall_seconds);
  return res;
}

}  // namespace jam
