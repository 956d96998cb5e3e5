// The solver's dump, its XDMF sidecar and checkpoints, on a shortened smoke run: the file
// passes the schema check with the scheduled frame counts; a checkpoint continues bit for
// bit; a run stopped like Ctrl-C, or killed with SIGKILL, and then resumed writes the same
// dump and ends in the same state as a run that was never stopped.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sim/output/checkpoint.hpp"
#include "sim/output/dump_writer.hpp"
#include "sim/output/run_profile.hpp"
#include "sim/schema/errors.hpp"
#include "sim/core/integrate.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/schema.hpp"
#include "sim/schema/schema_check.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/output/xdmf.hpp"

extern char** environ;

using namespace jam;
namespace fs = std::filesystem;
namespace sc = jam::schema;

namespace test_dump_writer {

// The smoke preset, shortened: ~42 000 steps (about 2 s here), 7 particle frames, 29
// contact frames (3 of them full), 134 wall samples.
SpreadingCase short_case() {
  SpreadingCase c = spreading_preset("smoke");
  c.spread_length = 0.5e-3;
  c.settle_time = 0.002;
  c.lift_time = 0.002;
  c.accel_time = 0.003;
  return c;
}

class DumpWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("jamscope_dumpw_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// Every bit of a particle's state, by id.
struct State {
  std::vector<std::int64_t> ids;
  std::vector<double> values;  // x, v, omega per id, in id order
  std::int64_t step = 0;
};

State state_of(const World& world) {
  std::vector<std::size_t> order(world.p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return world.p.id[a] < world.p.id[b]; });
  State s;
  s.step = world.step;
  for (std::size_t i : order) {
    s.ids.push_back(world.p.id[i]);
    for (const Vec3* v : {&world.p.x[i], &world.p.v[i], &world.p.omega[i]}) s.values.insert(s.values.end(), {v->x(), v->y(), v->z()});
  }
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_same_state(const State& a, const State& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_TRUE(same_bits(a.values, b.values)) << "positions/velocities differ";
}

struct Outcome {
  State final;
  DumpCounts counts;
  DumpSchedule schedule;
  bool stopped = false;
  std::optional<CaptureCounts> capture;
};

struct RunSetup {
  SpreadingCase c = short_case();
  std::string dump, checkpoint;
  std::function<bool(const World&, const DumpWriter&)> stop;  // nullptr: to the end
  std::function<void(const World&)> on_particle_frame;
  RunProfile* profile = nullptr;
};

// Fresh: a new dump from step 0. Resumed: make_world, load_checkpoint, reopen the dump.
Outcome run(const RunSetup& r, bool resume) {
  const Scene scene = build_spreading_scene(r.c);
  World world = make_world(scene);
  const DumpSchedule schedule = spreading_schedule(r.c, world.dt);
  CheckpointTags tags;
  DumpWriter dump = [&] {
    if (!resume) return DumpWriter::create(r.dump, scene, world, spreading_dump_meta(r.c));
    tags = load_checkpoint(r.checkpoint, world);
    return DumpWriter::resume(r.dump, scene, dump_counts_from(tags.counters, r.checkpoint));
  }();
  DumpRunOptions o;
  o.checkpoint_path = r.checkpoint;
  if (resume) {
    o.resumed = &tags;
    o.resumed_from = r.checkpoint;
  }
  if (r.stop) o.stop = [&](const World& ww) { return r.stop(ww, dump); };
  o.on_particle_frame = r.on_particle_frame;
  o.profile = r.profile;
  const DumpRunResult res = run_with_dump(world, dump, schedule, o);
  Outcome out;
  out.counts = dump.counts();
  dump.close();
  out.final = state_of(world);
  out.schedule = schedule;
  out.stopped = res.stopped;
  out.capture = res.capture;
  return out;
}

// Every growing dataset of the dump, as numbers (ints widened), for exact comparison.
const std::vector<std::string>& dump_datasets() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> d;
    for (const char* e : {sc::position, sc::velocity, sc::angular_velocity, sc::id, sc::box_edges, sc::base_force,
                          sc::blade_force, sc::blade_position})
      d.push_back(std::string(e) + "/value");
    for (const char* p : {sc::contacts_step, sc::contacts_time, sc::contacts_offset, sc::contacts_pair,
                          sc::contacts_normal_force, sc::contacts_tangential_force, sc::contacts_point,
                          sc::contacts_overlap, sc::timeseries_step, sc::timeseries_time})
      d.emplace_back(p);
    d.insert(d.end(), {std::string(sc::position) + "/step", std::string(sc::position) + "/time",
                       "/contacts/region_limited", "/contacts/region"});
    return d;
  }();
  return v;
}

void expect_same_dump(const std::string& a, const std::string& b) {
  const auto fa = h5::File::open(a), fb = h5::File::open(b);
  for (const auto& d : dump_datasets()) {
    ASSERT_EQ(fa.shape(d), fb.shape(d)) << d;
    const h5::Type t = fa.dataset_type(d);
    if (t == h5::Type::float64) {
      EXPECT_TRUE(same_bits(fa.read_doubles(d), fb.read_doubles(d))) << d;
    } else {
      EXPECT_EQ(fa.read_ints(d), fb.read_ints(d)) << d;
    }
  }
}

// Outputs of a schedule counted from its intervals (not from the schedule's own code).
struct Expected {
  std::int64_t particle_frames = 0, contact_frames = 0, full_frames = 0, samples = 0;
};
Expected expected_counts(const DumpSchedule& s) {
  const std::int64_t end = s.end_step;
  const auto multiples = [&](std::int64_t every) {
    std::set<std::int64_t> m;
    for (std::int64_t k = 0; k <= end; k += every) m.insert(k);
    m.insert(end);
    return m;
  };
  Expected e;
  e.particle_frames = static_cast<std::int64_t>(multiples(s.particle_every).size());
  e.samples = static_cast<std::int64_t>(multiples(s.signal_every).size());
  std::set<std::int64_t> full = multiples(s.full_contact_every), all = full;
  for (std::int64_t k = 0; k <= end; k += s.contact_every) all.insert(k);
  e.full_frames = static_cast<std::int64_t>(full.size());
  e.contact_frames = static_cast<std::int64_t>(all.size());
  return e;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}


TEST_F(DumpWriterTest, SmokeRunWritesAValidDumpOnSchedule) {
  RunSetup r;
  r.dump = file("run.h5");
  r.checkpoint = file("run.h5.checkpoint");
  const Outcome o = run(r, false);
  ASSERT_FALSE(o.stopped);

  const sc::SchemaReport rep = sc::check_dump(r.dump);
  ASSERT_TRUE(rep.ok()) << rep.messages().front();
  EXPECT_EQ(rep.optional_groups(), (std::vector<std::string>{"/contacts", "/timeseries", "/parameters"}));
  EXPECT_TRUE(rep.missing_parameters.empty()) << rep.missing_parameters.front();
  const Expected e = expected_counts(o.schedule);
  EXPECT_EQ(e.particle_frames, 7);  // 0, 2.5, ... 12.5 ms and the end
  EXPECT_EQ(rep.particle_frames, static_cast<std::size_t>(e.particle_frames));
  EXPECT_EQ(rep.box_frames, rep.particle_frames);
  EXPECT_EQ(rep.slots, 300u);
  EXPECT_EQ(rep.contact_frames, static_cast<std::size_t>(e.contact_frames));
  EXPECT_EQ(rep.samples, static_cast<std::size_t>(e.samples));
  EXPECT_EQ(rep.contact_rows, static_cast<std::size_t>(o.counts.contact_rows));
  EXPECT_GT(rep.contact_rows, 1000u);
  EXPECT_EQ(o.counts.particle_frames, e.particle_frames);

  const auto f = h5::File::open(r.dump);
  // Frames on the schedule's steps, times step x dt, the last one at the end.
  const auto steps = f.read_ints(std::string(sc::position) + "/step");
  const auto times = f.read_doubles(std::string(sc::position) + "/time");
  const double dt = f.read_double_attribute(sc::parameters, sc::param::time_step);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_TRUE(steps[k] % o.schedule.particle_every == 0 || steps[k] == o.schedule.end_step);
    EXPECT_EQ(times[k], static_cast<double>(steps[k]) * dt);
  }
  EXPECT_EQ(steps.back(), o.schedule.end_step);
  // Region-limited frames flagged, full ones at the full interval and the end.
  const auto cstep = f.read_ints(sc::contacts_step);
  const auto limited = f.read_ints("/contacts/region_limited");
  const auto region = f.read_doubles("/contacts/region");
  ASSERT_EQ(limited.size(), cstep.size());
  ASSERT_EQ(region.size(), 4 * cstep.size());
  EXPECT_EQ(f.read_string_attribute("/contacts/region", sc::unit_attr), sc::unit_m);
  std::int64_t full = 0;
  for (std::size_t k = 0; k < cstep.size(); ++k) {
    const bool is_full = cstep[k] % o.schedule.full_contact_every == 0 || cstep[k] == o.schedule.end_step;
    EXPECT_EQ(limited[k], is_full ? 0 : 1) << "contact frame " << k;
    full += is_full ? 1 : 0;
    EXPECT_LT(region[4 * k], region[4 * k + 1]);
    EXPECT_LT(region[4 * k + 2], region[4 * k + 3]);
  }
  EXPECT_EQ(full, e.full_frames);
  // Units on everything physical.
  for (const auto& [path, unit] : std::vector<std::pair<std::string, const char*>>{
           {std::string(sc::position) + "/value", sc::unit_m},
           {std::string(sc::velocity) + "/value", sc::unit_m_per_s},
           {std::string(sc::angular_velocity) + "/value", sc::unit_rad_per_s},
           {std::string(sc::box_edges) + "/value", sc::unit_m},
           {sc::box_origin, sc::unit_m},
           {sc::radius, sc::unit_m},
           {std::string(sc::position) + "/time", sc::unit_s},
           {sc::contacts_time, sc::unit_s},
           {sc::contacts_normal_force, sc::unit_N},
           {sc::contacts_tangential_force, sc::unit_N},
           {sc::contacts_point, sc::unit_m},
           {sc::contacts_overlap, sc::unit_m},
           {sc::timeseries_time, sc::unit_s},
           {std::string(sc::base_force) + "/value", sc::unit_N},
           {std::string(sc::blade_force) + "/value", sc::unit_N},
           {std::string(sc::blade_position) + "/value", sc::unit_m}})
    EXPECT_EQ(f.read_string_attribute(path, sc::unit_attr), unit) << path;

  // /parameters: the case's values and what the scene and world tell.
  const SpreadingCase c = short_case();
  const SpreadingLayout l = spreading_layout(c);
  const Scene scene = build_spreading_scene(c);
  const World w0 = make_world(scene);
  namespace pm = sc::param;
  const auto par = [&](const char* k) { return f.read_double_attribute(sc::parameters, k); };
  EXPECT_EQ(par(pm::gap_height), c.gap_height);
  EXPECT_EQ(par(pm::blade_speed), c.blade_speed);
  EXPECT_EQ(par(pm::blade_thickness), c.blade_thickness);
  EXPECT_EQ(par(pm::lift_start_time), l.lift_start_time);
  EXPECT_EQ(par(pm::motion_start_time), l.motion_start_time);
  EXPECT_EQ(par(pm::blade_start_x), l.blade_start_x);
  EXPECT_EQ(par(pm::layer_x_min), l.layer_x_min);
  EXPECT_EQ(par(pm::layer_x_max), l.layer_x_max);
  EXPECT_EQ(par(pm::base_top_z), 0.0);
  EXPECT_EQ(par(pm::base_roughness_ra), w0.rough.ra);
  EXPECT_NEAR(par(pm::base_roughness_ra), 3.1e-6, 0.3e-6);
  EXPECT_EQ(par(pm::surface_energy), c.surface_energy);
  EXPECT_EQ(par(pm::time_step), w0.dt);
  std::vector<double> d;
  for (const auto& p : scene.particles) d.push_back(2 * p.radius);
  EXPECT_EQ(par(pm::d90), number_percentile(d, 0.9));
  EXPECT_EQ(f.read_string_attribute(sc::parameters, pm::base_type), "rough");
  EXPECT_EQ(f.read_string_attribute(sc::parameters, pm::surface_energy_convention), "work_of_adhesion");
  EXPECT_EQ(f.read_string_attribute(sc::parameters, pm::config), scene.source_text);
  EXPECT_EQ(f.read_int_attribute(sc::parameters, pm::seed), 1);
  EXPECT_EQ(f.read_string_attribute(sc::parameters_walls, "-1"), "base");
  EXPECT_EQ(f.read_string_attribute(sc::parameters_walls, "-2"), "blade");
  EXPECT_EQ(f.read_string_attribute(sc::h5md_creator, sc::name_attr), "jamscope");

  // Slots: frame 0 holds ids 0..N-1 in order; the last frame the final state, bit for bit,
  // with the removed particles' slots empty.
  const std::size_t n = 300, T = steps.size();
  const auto ids = f.read_ints(std::string(sc::id) + "/value");
  for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(ids[k], static_cast<std::int64_t>(k));
  const auto pos = f.read_doubles(std::string(sc::position) + "/value", T - 1, 1);
  const auto vel = f.read_doubles(std::string(sc::velocity) + "/value", T - 1, 1);
  std::size_t empty = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t id = ids[(T - 1) * n + k];
    if (id == sc::empty_slot_id) {
      ++empty;
      EXPECT_TRUE(std::isnan(pos[3 * k]));
      continue;
    }
    const auto at = std::lower_bound(o.final.ids.begin(), o.final.ids.end(), id) - o.final.ids.begin();
    ASSERT_LT(static_cast<std::size_t>(at), o.final.ids.size());
    for (int c3 = 0; c3 < 3; ++c3) {
      EXPECT_EQ(pos[3 * k + c3], o.final.values[9 * at + c3]);
      EXPECT_EQ(vel[3 * k + c3], o.final.values[9 * at + 3 + c3]);
    }
  }
  EXPECT_EQ(empty, n - o.final.ids.size());

  // Wall signals: the blade's front face and bottom, rising then moving.
  const auto bp = f.read_doubles(std::string(sc::blade_position) + "/value");
  EXPECT_EQ(bp[0], l.blade_start_x);
  EXPECT_EQ(bp[2], 0.0);
  EXPECT_NEAR(bp[bp.size() - 1], c.gap_height, 1e-9);
  EXPECT_GT(bp[bp.size() - 3], l.blade_start_x + c.spread_length);
  EXPECT_EQ(bp[bp.size() - 2], 0.0);

  // The sidecar names every frame and the datasets it reads.
  EXPECT_EQ(xdmf_path_for(r.dump), file("run.xdmf"));
  const std::string x = read_text(file("run.xdmf"));
  EXPECT_EQ(count_of(x, "<Grid Name=\"frame "), T);
  EXPECT_EQ(count_of(x, "run.h5:/particles/grains/position/value"), T);
  EXPECT_EQ(count_of(x, "run.h5:/particles/grains/radius"), T);
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\" NumberOfElements=\"300\""), std::string::npos);
  // Frame 6 of 7: after the pipe in run.xdmf (XDMF 3), as a HyperSlab in run.xdmf2 (XDMF 2).
  EXPECT_NE(x.find("run.h5:/particles/grains/position/value|6 0 0:1 1 1:1 300 3:" + std::to_string(T) + " 300 3</DataItem>"),
            std::string::npos);
  EXPECT_NE(x.find("<Xdmf Version=\"3.0\">"), std::string::npos);
  const std::string x2 = read_text(file("run.xdmf2"));
  EXPECT_EQ(count_of(x2, "<Grid Name=\"frame "), T);
  EXPECT_NE(x2.find("<DataItem Dimensions=\"3 3\" Format=\"XML\">6 0 0 1 1 1 1 300 3</DataItem>"), std::string::npos);
  EXPECT_EQ(x2.find('|'), std::string::npos);
  // And the checkpoint is the final state's.
  EXPECT_EQ(read_checkpoint_info(r.checkpoint).step, o.schedule.end_step);
}

TEST_F(DumpWriterTest, ACheckpointContinuesBitForBit) {
  const Scene scene = build_spreading_scene(short_case());
  // Past the first contacts, rebuilds and removals are what histories and lists must carry.
  World a = make_world(scene);
  advance(a, 9000);
  const std::string path = file("state.checkpoint");
  save_checkpoint(path, a, CheckpointTags{{{"answer", 42}}, "fp", {}, {}});
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "a temporary was left: " << e.path();
  advance(a, 4000);

  World b = make_world(scene);
  const CheckpointTags tags = load_checkpoint(path, b);
  EXPECT_EQ(tags.counters.at("answer"), 42);
  EXPECT_EQ(tags.fingerprint, "fp");
  EXPECT_EQ(b.step, 9000);
  advance(b, 4000);
  expect_same_state(state_of(a), state_of(b));
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.removed_ids, b.removed_ids);
  EXPECT_EQ(a.timers.rebuilds, b.timers.rebuilds);
  for (std::size_t k = 0; k < a.walls.size(); ++k) EXPECT_EQ(a.walls[k].force, b.walls[k].force);

  // A world of another scene is refused, naming the file and what differs.
  SpreadingCase other = short_case();
  other.heap_particles = 200;
  World c = make_world(build_spreading_scene(other));
  try {
    load_checkpoint(path, c);
    ADD_FAILURE() << "loaded into another scene";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("particles at the start"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.step, 0);  // untouched
  EXPECT_THROW(load_checkpoint(file("missing.checkpoint"), c), IoError);
}

TEST_F(DumpWriterTest, AStoppedAndResumedRunWritesTheSameDumpAsAnUninterruptedOne) {
  RunSetup ref;
  ref.dump = file("ref.h5");
  ref.checkpoint = file("ref.h5.checkpoint");
  const Outcome a = run(ref, false);

  // Stopped as Ctrl-C does, on a particle frame's step (its checkpoint is the frame's) and
  // between frames (a checkpoint and an extra frame, which the resume drops).
  const std::int64_t frame_step = 2 * a.schedule.particle_every;
  for (const std::int64_t stop_at : {frame_step, frame_step + 1234}) {
    SCOPED_TRACE("stopped at step " + std::to_string(stop_at));
    RunSetup r;
    r.dump = file("run.h5");
    r.checkpoint = file("run.h5.checkpoint");
    r.stop = [&](const World& world, const DumpWriter&) { return world.step == stop_at; };
    const Outcome first = run(r, false);
    ASSERT_TRUE(first.stopped);
    EXPECT_EQ(first.final.step, stop_at);
    const std::size_t frames = stop_at == frame_step ? 3 : 4;  // 0, 2 frames (, the extra one)
    EXPECT_TRUE(sc::check_dump(r.dump).ok());
    EXPECT_EQ(sc::check_dump(r.dump).particle_frames, frames);
    EXPECT_EQ(read_checkpoint_info(r.checkpoint).step, stop_at);
    EXPECT_EQ(dump_counts_from(read_checkpoint_info(r.checkpoint).tags.counters, "").particle_frames, 3);
    EXPECT_EQ(count_of(read_text(file("run.xdmf")), "<Grid Name=\"frame "), frames);

    r.stop = nullptr;
    const Outcome second = run(r, true);
    ASSERT_FALSE(second.stopped);
    expect_same_state(a.final, second.final);
    EXPECT_EQ(a.counts, second.counts);
    EXPECT_TRUE(sc::check_dump(r.dump).ok());
    expect_same_dump(ref.dump, r.dump);
    EXPECT_EQ(read_text(file("ref.xdmf")), [&] {
      std::string x = read_text(file("run.xdmf"));
      for (auto p = x.find("run.h5"); p != std::string::npos; p = x.find("run.h5", p)) x.replace(p, 6, "ref.h5");
      return x;
    }());
  }

  // Resuming the finished run changes nothing.
  RunSetup done;
  done.dump = ref.dump;
  done.checkpoint = ref.checkpoint;
  const Outcome third = run(done, true);
  EXPECT_FALSE(third.stopped);
  EXPECT_EQ(third.counts, a.counts);
  expect_same_state(a.final, third.final);
  expect_same_dump(file("run.h5"), ref.dump);
}

// With jam-triggered capture on: dense frames near the blade while the push on the base is
// above its running baseline, in time order among the scheduled ones, each saying why; and a
// run stopped between frames (the delay line then holds frames) and resumed writes the same
// dump, /contacts/capture included.
TEST_F(DumpWriterTest, CapturedFramesAreInTimeOrderAndSurviveAStopAndResume) {
  RunSetup ref;
  ref.c.capture_interval = 20e-6;
  ref.c.capture_baseline_span = 2e-3;  // the short run is 13 ms long: a window it can fill
  ref.c.capture_sigmas = 3.0;
  ref.c.capture_pre = 0.3e-3;
  ref.c.capture_post = 0.2e-3;
  ref.dump = file("ref.h5");
  ref.checkpoint = file("ref.h5.checkpoint");
  const Outcome a = run(ref, false);
  ASSERT_TRUE(a.capture.has_value());
  EXPECT_GT(a.capture->captures, 0);
  EXPECT_GT(a.capture->frames_written, 0);
  ASSERT_TRUE(sc::check_dump(ref.dump).ok());
  {
    const auto f = h5::File::open(ref.dump);
    const std::vector<double> t = f.read_doubles(sc::contacts_time);
    const std::vector<std::int64_t> why = f.read_ints("/contacts/capture");
    ASSERT_EQ(why.size(), t.size());
    EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
    EXPECT_EQ(std::adjacent_find(t.begin(), t.end()), t.end()) << "a step written twice";
    std::map<std::int64_t, std::int64_t> by_code;
    for (std::int64_t w : why) ++by_code[w];
    const Expected e = expected_counts(a.schedule);
    EXPECT_EQ(by_code[0], e.contact_frames);  // the schedule's frames, all of them
    EXPECT_GT(by_code[1], 0);                 // before the rise
    EXPECT_GT(by_code[2], 0);                 // above the threshold
    EXPECT_EQ(by_code[1] + by_code[2] + by_code[3], a.capture->frames_written);
    EXPECT_DOUBLE_EQ(f.read_double_attribute(sc::parameters, "capture_interval"), 20e-6);
  }
  // The same physics as without capture: the frames are only read from the state.
  RunSetup plain;
  plain.dump = file("plain.h5");
  plain.checkpoint = file("plain.h5.checkpoint");
  expect_same_state(run(plain, false).final, a.final);

  const std::int64_t stop_at = 2 * a.schedule.particle_every + 1234;
  RunSetup r = ref;
  r.dump = file("run.h5");
  r.checkpoint = file("run.h5.checkpoint");
  r.stop = [&](const World& world, const DumpWriter&) { return world.step == stop_at; };
  ASSERT_TRUE(run(r, false).stopped);
  EXPECT_TRUE(sc::check_dump(r.dump).ok());
  r.stop = nullptr;
  const Outcome second = run(r, true);
  expect_same_state(a.final, second.final);
  EXPECT_EQ(a.counts, second.counts);
  expect_same_dump(ref.dump, r.dump);
  const auto fa = h5::File::open(ref.dump), fb = h5::File::open(r.dump);
  EXPECT_EQ(fa.read_ints("/contacts/capture"), fb.read_ints("/contacts/capture"));
}

// The run profile of a run stopped and resumed covers the whole run: the same samples (steps,
// particles, contacts, particle-steps) as the run that went through, its wall clock going on.
TEST_F(DumpWriterTest, TheProfileOfAResumedRunCoversTheWholeRun) {
  RunSetup ref;
  ref.dump = file("ref.h5");
  ref.checkpoint = file("ref.h5.checkpoint");
  RunProfile whole(500, {777});
  ref.profile = &whole;
  const Outcome a = run(ref, false);
  RunSetup r;
  r.dump = file("run.h5");
  r.checkpoint = file("run.h5.checkpoint");
  const std::int64_t stop_at = 2 * a.schedule.particle_every + 1234;
  r.stop = [&](const World& world, const DumpWriter&) { return world.step == stop_at; };
  RunProfile first(500, {777});
  r.profile = &first;
  ASSERT_TRUE(run(r, false).stopped);
  r.stop = nullptr;
  RunProfile second(500, {777});  // restored from the checkpoint
  r.profile = &second;
  run(r, true);
  const auto& s = second.samples();
  const auto& w = whole.samples();
  // The stopped run sampled the step it stopped at; the whole run did not.
  std::vector<ProfileSample> resumed_without_stop;
  for (const auto& x : s)
    if (x.step != stop_at) resumed_without_stop.push_back(x);
  ASSERT_EQ(resumed_without_stop.size(), w.size());
  EXPECT_EQ(w.front().step, 0);
  EXPECT_EQ(w.back().step, a.schedule.end_step);
  EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const ProfileSample& x) { return x.step == 777; }));
  for (std::size_t k = 0; k < w.size(); ++k) {
    EXPECT_EQ(resumed_without_stop[k].step, w[k].step);
    EXPECT_EQ(resumed_without_stop[k].particles, w[k].particles);
    EXPECT_EQ(resumed_without_stop[k].contacts, w[k].contacts);
    EXPECT_EQ(resumed_without_stop[k].particle_steps, w[k].particle_steps);
    EXPECT_EQ(resumed_without_stop[k].rebuilds, w[k].rebuilds);
    if (k > 0) {
      EXPECT_GE(resumed_without_stop[k].wall, resumed_without_stop[k - 1].wall);
    }
  }
  // Every step counted once: between the particles at the end and at the start, per step.
  const double steps = static_cast<double>(a.schedule.end_step);
  EXPECT_LE(w.back().particle_steps, steps * (w.front().particles + w.front().removed));
  EXPECT_GE(w.back().particle_steps, steps * w.back().particles);
}

TEST(DumpSchedule, AScenesCaptureSettingsReachItsSchedule) {
  Scene scene;
  scene.run.duration = 1e-3;
  scene.capture.interval = 2e-5;
  scene.capture.pre = 3e-4;
  const DumpSchedule s = scene_schedule(scene, 1e-7);
  EXPECT_TRUE(s.capture.enabled());
  EXPECT_EQ(s.capture.interval, 2e-5);
  EXPECT_EQ(s.capture.pre, 3e-4);
  EXPECT_FALSE(scene_schedule(Scene{}, 1e-7).capture.enabled());
}

// The child half of the SIGKILL test: writes the short run's dump and tells its parent
// (through a pipe) when it has flushed rows beyond its last checkpoint; the parent then
// kills it. Skipped unless started by that test.
TEST(DumpWriterKill, ChildWriter) {
  const char* path = std::getenv("JAMSCOPE_DUMP_CHILD");
  const char* fd_text = std::getenv("JAMSCOPE_DUMP_CHILD_FD");
  if (path == nullptr || fd_text == nullptr) GTEST_SKIP() << "the writer half of DumpWriterTest.AKilledRun...";
  const int fd = std::atoi(fd_text);
  RunSetup r;
  r.dump = path;
  r.checkpoint = std::string(path) + ".checkpoint";
  std::int64_t frames = 0, contacts_at_checkpoint = 0;
  bool told = false;
  r.on_particle_frame = [&](const World&) { ++frames; };
  r.stop = [&](const World&, const DumpWriter& d) {
    // Asked between steps, when every frame written so far has been flushed: two particle
    // frames (so a checkpoint), then two more contact frames beyond it.
    if (frames == 2 && contacts_at_checkpoint == 0) contacts_at_checkpoint = d.counts().contact_frames;
    if (!told && frames >= 2 && d.counts().contact_frames >= contacts_at_checkpoint + 2) {
      const char byte = 'k';
      told = ::write(fd, &byte, 1) == 1;
    }
    return false;
  };
  run(r, false);
}

TEST_F(DumpWriterTest, AKilledRunKeepsItsFlushedFramesAndResumesToTheSameDump) {
  const std::string path = file("run.h5");
  // The child: this test binary, running only DumpWriterKill.ChildWriter (a fresh process, so no
  // OpenMP or HDF5 state is shared with this one).
  int pipe_fd[2];
  ASSERT_EQ(::pipe(pipe_fd), 0);
  std::vector<std::string> env_text;
  for (char** e = environ; *e != nullptr; ++e) env_text.emplace_back(*e);
  env_text.push_back("JAMSCOPE_DUMP_CHILD=" + path);
  env_text.push_back("JAMSCOPE_DUMP_CHILD_FD=" + std::to_string(pipe_fd[1]));
  std::vector<char*> envp;
  for (auto& s : env_text) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string self = fs::read_symlink("/proc/self/exe").string(), filter = "--gtest_filter=DumpWriterKill.ChildWriter";
  char* argv[] = {self.data(), filter.data(), nullptr};
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fd[0]);
    ::execve(self.c_str(), argv, envp.data());
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  pollfd p{pipe_fd[0], POLLIN, 0};
  const int ready = ::poll(&p, 1, 60000);
  char byte = 0;
  const bool told = ready == 1 && ::read(pipe_fd[0], &byte, 1) == 1;
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(pipe_fd[0]);
  ASSERT_TRUE(told) << "the writer stopped before it had flushed frames (status " << status << ")";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  // Everything flushed before the kill is there and readable.
  const sc::SchemaReport rep = sc::check_dump(path);
  ASSERT_TRUE(rep.ok()) << rep.messages().front();
  EXPECT_EQ(rep.particle_frames, 2u);
  const CheckpointInfo info = read_checkpoint_info(path + ".checkpoint");
  const DumpCounts at_checkpoint = dump_counts_from(info.tags.counters, "checkpoint");
  EXPECT_EQ(at_checkpoint.particle_frames, 2);
  EXPECT_GE(static_cast<std::int64_t>(rep.contact_frames), at_checkpoint.contact_frames + 2);
  EXPECT_GT(static_cast<std::int64_t>(rep.samples), at_checkpoint.samples);
  {
    const auto f = h5::File::open(path);
    const auto ids = f.read_ints(std::string(sc::id) + "/value");
    for (std::size_t k = 0; k < rep.particle_frames; ++k) {
      const auto x = f.read_doubles(std::string(sc::position) + "/value", k, 1);
      for (std::size_t s = 0; s < rep.slots; ++s)
        if (ids[k * rep.slots + s] >= 0) {
          ASSERT_TRUE(std::isfinite(x[3 * s])) << "frame " << k << " slot " << s;
        }
    }
    const auto o = f.read_ints(sc::contacts_offset);
    EXPECT_EQ(static_cast<std::size_t>(o.back()), rep.contact_rows);
  }

  // Resumed from its checkpoint (the rows after it are cut), it ends like a run never killed.
  RunSetup r;
  r.dump = path;
  r.checkpoint = path + ".checkpoint";
  const Outcome resumed = run(r, true);
  RunSetup ref;
  ref.dump = file("ref.h5");
  const Outcome a = run(ref, false);
  expect_same_state(a.final, resumed.final);
  EXPECT_EQ(a.counts, resumed.counts);
  expect_same_dump(ref.dump, path);
}

TEST(Xdmf, PathsAndEscaping) {
  EXPECT_EQ(xdmf_path_for("out/run.h5"), "out/run.xdmf");
  EXPECT_EQ(xdmf_path_for("run.hdf5"), "run.hdf5.xdmf");
  EXPECT_EQ(xdmf2_path_for("out/run.h5"), "out/run.xdmf2");
  XdmfFrames f;
  f.h5_file = "a&b.h5";
  f.slots = 2;
  f.times = {0.0, 1e-3};
  const std::string x = xdmf_text(f, XdmfForm::xdmf3_pipe);
  EXPECT_EQ(count_of(x, "a&amp;b.h5:/particles/grains/id/value|"), 2u);
  EXPECT_NE(x.find("<Time Value=\"0.001\"/>"), std::string::npos);
  EXPECT_NE(x.find("NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">a&amp;b.h5:/particles/grains/id/value|1 0:1 1:1 2:2 2</DataItem>"),
            std::string::npos);
  const std::string x2 = xdmf_text(f, XdmfForm::xdmf2_hyperslab);
  EXPECT_EQ(count_of(x2, "a&amp;b.h5:/particles/grains/id/value<"), 2u);
  EXPECT_NE(x2.find("<DataItem Dimensions=\"3 2\" Format=\"XML\">1 0 1 1 1 2</DataItem>"), std::string::npos);
}

}  // namespace test_dump_writer
