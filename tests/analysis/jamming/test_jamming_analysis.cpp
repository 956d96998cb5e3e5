// The jamming pipeline (`jamscope analyse`) end to end on synthetic dumps with
// known answers: a 0.5 s base-force signal at 0.1 ms (noise, drift, three
// short pulses and one long plateau with fluctuations) and ~2000 contact
// frames, with a blade-base chain planted in every frame of the long jam and
// another in one frame of a short jam. The pipeline must find exactly the
// planted events with the right classes, place them at x = U t - th, and
// recover the chains' ids, size ratio, d_max/gap and persistence exactly.
// Also: the outputs carry every key of analysis-outputs.md; missing groups
// give nulls and notes; bad input is an error naming the file and dataset
// and leaves no summary.json; the parameter echo reads back; and the plot
// module's ticks and PNG output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/jamming/jamming_analysis.hpp"
#include "analysis/plot/figure.hpp"
#include "analysis/plot/ticks.hpp"
#include "sim/schema/errors.hpp"
#include "tests/support/synthetic_dump.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_jamming_analysis {

namespace fs = std::filesystem;
using nlohmann::json;
using jam::pipeline::AnalysisParams;
using jam::jamming::JammingAnalysis;
using jam::jamming::Signal;
using jam::signal::JamClass;
using Vec3 = jam::network::Vec3;

// ---------------------------------------------------------------- the planted case

// /parameters as synthetic_dump.hpp's writer sets them.
constexpr double gap = 1.0e-4;          // [m]
constexpr double speed = 5.0e-3;        // [m/s] U
constexpr double thickness = 2.0e-4;    // [m] th
constexpr double motion_start = 0.002;  // [s]
constexpr double start_x = 1.0e-4;      // [m] front face at motion_start
constexpr double base_top = 0.0;        // [m]

constexpr double step_dt = 1e-5;  // [s] the writer's time_step
constexpr std::int64_t sample_every = 10;    // 0.1 ms
constexpr std::int64_t contact_every = 25;   // 0.25 ms: 2001 frames in 0.5 s
constexpr std::int64_t particle_every = 500;  // 5 ms
constexpr std::int64_t last_step = 50000;     // 0.5 s
constexpr std::size_t background = 120;       // weakly loaded particles
constexpr std::size_t background_contacts = 150;  // per contact frame

constexpr double level = 20e-3;  // [N] mean push of the heap on the base
constexpr double sigma = 0.4e-3;  // [N] noise
constexpr double f_weak = 1e-4;   // [N] mean background contact force
constexpr double f_jam = 5e-3;    // [N] contact force along a jammed chain

double blade_front(double t) { return start_x + speed * std::max(0.0, t - motion_start); }

struct Planted {
  double t0, t1;  // [s]
  JamClass cls;
  double amplitude;  // [N]
};
// The paper's long jam at 2.0 D90 lasted 0.3025-0.3135 s; short ones ~1 ms.
const std::vector<Planted> k_planted = {
    {0.0800, 0.0810, JamClass::short_jam, 30 * sigma},
    {0.1500, 0.1515, JamClass::short_jam, 50 * sigma},
    {0.3025, 0.3135, JamClass::long_jam, 40 * sigma},
    {0.4000, 0.4008, JamClass::short_jam, 25 * sigma},
};

// Planted chains (ids < 1000; the background has 1000+).
constexpr std::int64_t id_long_large = 11, id_long_small = 12;    // long jam, size ratio 2
constexpr std::int64_t id_short_large = 21, id_short_small = 22;  // short jam, size ratio 1.3
constexpr double r_long_large = 40e-6, r_long_small = 20e-6;      // d_max / gap = 0.8
constexpr double r_short_large = 40e-6, r_short_small = 40e-6 / 1.3;
constexpr double t_short_chain = 0.15075;  // the one contact frame of the short jam's chain

// mt19937's output is fixed by the standard, the distributions are not.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : gen_(seed) {}
  double uniform() { return (static_cast<double>(gen_()) + 0.5) / 4294967296.0; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double gauss() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }
  double exponential(double mean) { return -mean * std::log(uniform()); }
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(gen_() % n); }

 private:
  std::mt19937 gen_;
};

// The jam force at t: raised-cosine pulses for short jams; for the long jam a
// plateau with 0.5 ms ramps whose top fluctuates by up to +-25 % (the small
// particle rolling around the large one, paper Fig. 7c-d).
double jam_force(double t, const std::vector<Planted>& planted) {
  double f = 0.0;
  for (const Planted& p : planted) {
    if (t < p.t0 || t > p.t1) continue;
    const double u = t - p.t0, d = p.t1 - p.t0;
    if (p.cls == JamClass::short_jam) {
      const double s = std::sin(std::numbers::pi * u / d);
      f += p.amplitude * s * s;
    } else {
      const double env = std::min({1.0, u / 0.5e-3, (d - u) / 0.5e-3});
      const double wobble = 0.15 * std::sin(2.0 * std::numbers::pi * u / 2.7e-3) +
                            0.10 * std::sin(2.0 * std::numbers::pi * u / 0.7e-3);
      f += p.amplitude * std::max(0.0, env) * (1.0 + wobble);
    }
  }
  return f;
}

struct Case {
  bool contacts = true;
  bool timeseries = true;
  bool nan_in_base_force = false;
  bool flip_base_force = false;  // stored as the base's force on the particles (the other sign)
};

Vec3 unit(const Vec3& v) {
  const double n = jam::network::norm(v);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Positions of the four planted particles relative to the blade at time t:
// the small one of each chain under the bottom face, touching it, the large
// one on the base, touching the small one ahead of it.
struct ChainGeometry {
  Vec3 small, large;
};
ChainGeometry chain_at(double t, double r_small, double r_large, double x_offset, double y) {
  const double x = blade_front(t);
  const double z_small = gap - r_small, z_large = r_large;
  const double dz = z_small - z_large, d = r_small + r_large;
  const double dx = std::sqrt(d * d - dz * dz);
  return {{x - x_offset, y, z_small}, {x - x_offset + dx, y, z_large}};
}

// The whole synthetic run as the writer's Truth.
jam::testdump::Truth make_case(const Case& c) {
  namespace sc = jam::schema;
  jam::testdump::Truth t;
  jam::testdump::Options& o = t.options;
  o.slots = 4 + background;
  o.contacts = c.contacts;
  o.timeseries = c.timeseries;
  o.parameters = true;
  t.dt = step_dt;
  t.config = "# synthetic jamming case\n";
  t.edges = {4e-3, 1e-3, 1.5e-3};

  Rng rng(7);
  t.radius = {r_long_large, r_long_small, r_short_large, r_short_small};
  std::vector<std::int64_t> ids = {id_long_large, id_long_small, id_short_large, id_short_small};
  std::vector<Vec3> bg;
  for (std::size_t k = 0; k < background; ++k) {
    const double r = rng.uniform(15e-6, 35e-6);
    t.radius.push_back(r);
    ids.push_back(1000 + static_cast<std::int64_t>(k));
    bg.push_back({rng.uniform(0.0, 3e-3), rng.uniform(0.0, 1e-3), rng.uniform(r, 1e-3)});
  }
  t.species.assign(o.slots, 0);

  // Particle frames: the chains ride with the blade, the background stands still.
  for (std::int64_t step = 0; step <= last_step; step += particle_every) {
    const double time = static_cast<double>(step) * step_dt;
    t.particle_steps.push_back(step);
    t.particle_times.push_back(time);
    t.ids.push_back(ids);
    std::vector<double> p;
    const ChainGeometry lc = chain_at(time, r_long_small, r_long_large, 30e-6, 0.2e-3);
    const ChainGeometry shc = chain_at(time, r_short_small, r_short_large, 100e-6, 0.6e-3);
    for (const Vec3& v : {lc.large, lc.small, shc.large, shc.small}) p.insert(p.end(), v.begin(), v.end());
    for (const Vec3& v : bg) p.insert(p.end(), v.begin(), v.end());
    t.position.push_back(p);
    t.velocity.emplace_back(3 * o.slots, 0.0);
    t.angular_velocity.emplace_back(3 * o.slots, 0.0);
  }
  o.particle_frames = t.particle_steps.size();

  if (c.contacts) {
    auto push3 = [](std::vector<double>& v, const Vec3& x) { v.insert(v.end(), x.begin(), x.end()); };
    auto contact = [&](std::int64_t a, std::int64_t b, const Vec3& fn, const Vec3& point) {
      t.pair.push_back(a);
      t.pair.push_back(b);
      push3(t.normal_force, fn);
      push3(t.tangential_force, {0.0, 0.0, 0.0});
      push3(t.point, point);
      t.overlap.push_back(1e-8);
    };
    // A compressive contact of magnitude f between two particles at xa, xb.
    auto pp = [&](std::int64_t a, const Vec3& xa, double ra, std::int64_t b, const Vec3& xb, double f) {
      const Vec3 n = unit(jam::network::sub(xa, xb));
      contact(a, b, {f * n[0], f * n[1], f * n[2]}, {xa[0] - ra * n[0], xa[1] - ra * n[1], xa[2] - ra * n[2]});
    };
    // Which particle-frame positions a contact frame's table will hold.
    auto table_time = [&](double tc) {
      return std::round(tc / (static_cast<double>(particle_every) * step_dt)) *
             static_cast<double>(particle_every) * step_dt;
    };
    t.offsets.push_back(0);
    Rng crng(11);
    for (std::int64_t step = 0; step <= last_step; step += contact_every) {
      const double tc = static_cast<double>(step) * step_dt;
      t.contact_steps.push_back(step);
      t.contact_times.push_back(tc);
      for (std::size_t k = 0; k < background_contacts; ++k) {
        const std::size_t a = crng.index(background), b = (a + 1 + crng.index(background - 1)) % background;
        pp(1000 + static_cast<std::int64_t>(a), bg[a], t.radius[4 + a], 1000 + static_cast<std::int64_t>(b), bg[b],
           crng.exponential(f_weak));
      }
      for (std::size_t k = 0; k < 10; ++k) {  // weak wall contacts, below any mean
        const std::size_t a = crng.index(background);
        contact(1000 + static_cast<std::int64_t>(a), k % 2 ? sc::base_wall_id : sc::blade_wall_id,
                {0.0, 0.0, 0.2 * f_weak}, {bg[a][0], bg[a][1], 0.0});
      }
      const double tp = table_time(tc);
      const ChainGeometry lc = chain_at(tp, r_long_small, r_long_large, 30e-6, 0.2e-3);
      const ChainGeometry shc = chain_at(tp, r_short_small, r_short_large, 100e-6, 0.6e-3);
      // The chain particles always touch a background particle weakly: weak
      // neighbours must not join a jam.
      pp(id_long_large, lc.large, r_long_large, 1000, bg[0], 0.3 * f_weak);
      pp(id_short_large, shc.large, r_short_large, 1001, bg[1], 0.3 * f_weak);
      const bool long_on = tc >= 0.3025 - 1e-12 && tc <= 0.3135 + 1e-12;
      const bool short_on = std::abs(tc - t_short_chain) < 1e-9;
      // Blade -> small -> large -> base, f_jam along the whole chain.
      auto chain = [&](std::int64_t small, std::int64_t large, const ChainGeometry& g, double r_large) {
        contact(small, sc::blade_wall_id, {0.0, 0.0, -f_jam}, {g.small[0], g.small[1], gap});
        pp(large, g.large, r_large, small, g.small, f_jam);
        contact(large, sc::base_wall_id, {0.0, 0.0, f_jam}, {g.large[0], g.large[1], base_top});
      };
      if (long_on) chain(id_long_small, id_long_large, lc, r_long_large);
      if (short_on) chain(id_short_small, id_short_large, shc, r_short_large);
      t.offsets.push_back(static_cast<std::int64_t>(t.overlap.size()));
    }
    o.contact_frames = t.contact_steps.size();
  }

  if (c.timeseries) {
    Rng srng(3);
    // The blade force carries the long jam and the first short one only, so a
    // test can tell which signal was analysed.
    const std::vector<Planted> blade_planted = {k_planted[0], k_planted[2]};
    for (std::int64_t step = 0; step <= last_step; step += sample_every) {
      const double ts = static_cast<double>(step) * step_dt;
      t.sample_steps.push_back(step);
      t.sample_times.push_back(ts);
      const double drift = 4.0 * sigma * ts / 0.5 + 3.0 * sigma * std::sin(2.0 * std::numbers::pi * ts / 0.8);
      const double push = level + drift + jam_force(ts, k_planted) + sigma * srng.gauss();
      const double blade = 0.8 * level + drift + jam_force(ts, blade_planted) + sigma * srng.gauss();
      // The force of the particles on the walls: down on the base, backwards on the blade.
      t.base_force.insert(t.base_force.end(), {1e-4 * srng.gauss(), 0.0, -push});
      t.blade_force.insert(t.blade_force.end(), {-blade, 0.0, 0.1 * blade});
      t.blade_position.insert(t.blade_position.end(), {blade_front(ts), 0.0, base_top + gap});
    }
    o.samples = t.sample_steps.size();
    if (c.nan_in_base_force) t.base_force[3 * 1234 + 2] = std::nan("");
    if (c.flip_base_force)
      for (double& v : t.base_force) v = -v;
  }
  return t;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool any_note(const std::vector<std::string>& notes, const std::string& part) {
  return std::any_of(notes.begin(), notes.end(), [&](const std::string& n) { return contains(n, part); });
}

using jam::testing::io_error_of;

// One dump of the full case for the whole suite: writing it is most of the cost.
class Jamming : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new jam::testing::ScratchDir("analyse_suite");
    dir_ = &scratch_->path();
    dump_ = new std::string((*dir_ / "case.h5").string());
    const auto t0 = std::chrono::steady_clock::now();
    jam::testdump::Truth truth = make_case({});
    jam::testdump::Writer w(*dump_, truth);
    w.write_all();
    write_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() {
    delete scratch_;
    delete dump_;
  }

  static jam::testing::ScratchDir* scratch_;
  static const fs::path* dir_;
  static std::string* dump_;
  static double write_seconds_;
};
jam::testing::ScratchDir* Jamming::scratch_ = nullptr;
const fs::path* Jamming::dir_ = nullptr;
std::string* Jamming::dump_ = nullptr;
double Jamming::write_seconds_ = 0.0;

const jam::jamming::EventAnalysis* event_overlapping(const JammingAnalysis& a, const Planted& p) {
  const jam::jamming::EventAnalysis* found = nullptr;
  for (const auto& ev : a.events) {
    if (ev.event.t_end >= p.t0 && ev.event.t_start <= p.t1) {
      EXPECT_EQ(found, nullptr) << "two events overlap the jam planted at " << p.t0;
      found = &ev;
    }
  }
  return found;
}

// ---------------------------------------------------------------- the pipeline

TEST_F(Jamming, FindsThePlantedEventsClassesLayerPositionsAndClusters) {
  const jam::dump::Dump d = jam::dump::open_dump(*dump_);
  ASSERT_EQ(d.contact_frame_count(), 2001u);
  const JammingAnalysis a = jam::jamming::analyse_jamming(d, AnalysisParams{});
  ASSERT_TRUE(a.signal_available);
  ASSERT_EQ(a.time.size(), 5001u);
  ASSERT_EQ(a.events.size(), k_planted.size()) << "every planted jam found, none invented";
  EXPECT_EQ(a.count(JamClass::short_jam), 3u);
  EXPECT_EQ(a.count(JamClass::long_jam), 1u);
  // The noise estimate is the planted sigma: the analysed signal is -F_z.
  EXPECT_NEAR(a.settings.noise, sigma, 0.1 * sigma);
  EXPECT_NEAR(a.force[0], level, 5 * sigma);  // the push: positive, though F_z < 0
  ASSERT_TRUE(a.blade_source.has_value());
  EXPECT_EQ(*a.blade_source, jam::jamming::BladePath::Source::blade_position);
  EXPECT_TRUE(a.clusters_computed);

  for (const Planted& p : k_planted) {
    SCOPED_TRACE("planted at " + std::to_string(p.t0));
    const auto* ev = event_overlapping(a, p);
    ASSERT_NE(ev, nullptr);
    const auto& e = ev->event;
    EXPECT_EQ(e.jam_class, p.cls);
    EXPECT_GE(e.t_peak, p.t0);
    EXPECT_LE(e.t_peak, p.t1);
    EXPECT_NEAR(e.t_start, p.t0, 0.5e-3);
    EXPECT_NEAR(e.t_end, p.t1, 0.5e-3);
    EXPECT_GT(e.peak_force, level);  // a magnitude, above the heap's push
    EXPECT_GT(e.prominence, 5 * sigma);
    EXPECT_GT(e.impulse, 0.0);
    // x_layer = U t - th with t from motion_start and x from blade_start_x,
    // within one sample of blade travel.
    ASSERT_TRUE(ev->x_layer.has_value());
    const double expected = start_x + speed * (e.t_peak - motion_start) - thickness;
    EXPECT_NEAR(*ev->x_layer, expected, speed * 1e-4);
    ASSERT_TRUE(ev->clusters.has_value());
    EXPECT_GE(ev->contact_frames, 2u);
  }

  // Short jams without a planted chain: none invented.
  EXPECT_TRUE(event_overlapping(a, k_planted[0])->clusters->empty());
  EXPECT_TRUE(event_overlapping(a, k_planted[3])->clusters->empty());

  // The short jam's chain, seen in one frame of several: not persistent.
  {
    const auto* ev = event_overlapping(a, k_planted[1]);
    ASSERT_EQ(ev->clusters->size(), 1u);
    const auto& c = ev->clusters->front();
    EXPECT_EQ(c.particle_ids, (std::vector<std::int64_t>{id_short_small, id_short_large}));  // blade side first
    EXPECT_EQ(c.diameters, (std::vector<double>{2 * r_short_small, 2 * r_short_large}));
    EXPECT_NEAR(c.size_ratio, 1.3, 1e-12);
    EXPECT_NEAR(c.largest_to_gap, 0.8, 1e-12);
    EXPECT_FALSE(c.persistent);
    EXPECT_EQ(c.frames_jammed, 1u);
    EXPECT_EQ(c.event_frames, ev->contact_frames);
    EXPECT_DOUBLE_EQ(c.time, t_short_chain);
    EXPECT_NEAR(c.max_contact_force, f_jam, 1e-15);
  }
  // The long jam's chain, the same particles in every frame: persistent.
  {
    const auto* ev = event_overlapping(a, k_planted[2]);
    ASSERT_EQ(ev->clusters->size(), 1u);
    const auto& c = ev->clusters->front();
    EXPECT_EQ(c.particle_ids, (std::vector<std::int64_t>{id_long_small, id_long_large}));
    EXPECT_EQ(c.cluster_ids, (std::vector<std::int64_t>{id_long_large, id_long_small}));
    EXPECT_DOUBLE_EQ(c.size_ratio, 2.0);
    EXPECT_NEAR(c.largest_to_gap, 0.8, 1e-12);
    EXPECT_TRUE(c.persistent);
    EXPECT_EQ(c.frames_jammed, c.event_frames);
    EXPECT_GE(c.event_frames, 40u);  // 11 ms of frames every 0.25 ms
    // The chain leans from its base contact to its blade contact by atan(dx / gap).
    const double dz = (gap - r_long_small) - r_long_large, dd = r_long_small + r_long_large;
    const double dx = std::sqrt(dd * dd - dz * dz);
    EXPECT_NEAR(c.angle_from_vertical_deg, std::atan2(dx, gap) * 180.0 / std::numbers::pi, 1e-9);
    ASSERT_EQ(ev->cluster_thresholds.size(), 1u);
    EXPECT_GT(ev->cluster_thresholds[0], 0.0);
    EXPECT_LT(ev->cluster_thresholds[0], f_jam);
  }
}

TEST_F(Jamming, BladeForceXIsAnalysedAsThePushOnTheBlade) {
  const jam::dump::Dump d = jam::dump::open_dump(*dump_);
  AnalysisParams p;
  p.signal = Signal::blade_force_x;
  const JammingAnalysis a = jam::jamming::analyse_jamming(d, p);
  // The blade signal carries two of the four jams, as planted; -F_x is positive.
  ASSERT_EQ(a.events.size(), 2u);
  EXPECT_EQ(a.events[0].event.jam_class, JamClass::short_jam);
  EXPECT_EQ(a.events[1].event.jam_class, JamClass::long_jam);
  EXPECT_GT(a.force[100], 0.0);
  EXPECT_TRUE(any_note(a.notes, "-F_x of /timeseries/blade_force/value"));
}

TEST_F(Jamming, ShortLongBoundaryIsAParameter) {
  const jam::dump::Dump d = jam::dump::open_dump(*dump_);
  AnalysisParams p;
  p.events.long_min_duration = 0.02;  // the 11 ms jam is now short
  const JammingAnalysis a = jam::jamming::analyse_jamming(d, p);
  EXPECT_EQ(a.count(JamClass::short_jam), 4u);
  EXPECT_EQ(a.count(JamClass::long_jam), 0u);
}

TEST_F(Jamming, WritesEveryKeyOfTheOutputsDocumentAndIsFast) {
  const fs::path out = *dir_ / "out";
  jam::pipeline::OutputOptions opt;
  opt.invocation = {{"test", true}};
  const auto t0 = std::chrono::steady_clock::now();
  const jam::pipeline::AnalyseRun run = jam::pipeline::analyse_to_directory(*dump_, out, AnalysisParams{}, opt);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  {
    const jam::dump::Dump d = jam::dump::open_dump(*dump_);
    std::size_t rows = 0;
    for (std::size_t k = 0; k < d.contact_frame_count(); ++k) rows += d.contact_count(k);
    std::printf("[ timing   ] synthetic dump (%zu samples, %zu contact frames, %zu contact rows, %zu particle "
                "frames) written in %.2f s; analysed in %.3f s (open + analyse %.3f s, outputs %.3f s)\n",
                run.analysis.time.size(), d.contact_frame_count(), rows, d.particle_frame_count(), write_seconds_,
                seconds, run.read_and_analyse_seconds, run.write_seconds);
  }
  EXPECT_LT(seconds, 10.0) << "the analysis of a 0.5 s run must take seconds";

  // Nothing but the outputs: the temporaries are gone.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"clusters.csv", "clusters.png", "events.csv", "layer.png",
                                             "layer_class_ratio.csv", "layer_columns.csv", "layer_depth_spectrum.csv", "layer_laguerre.csv", "layer_mask.png",
                                             "layer_packing.csv", "layer_profile.csv", "layer_quality.png",
                                             "layer_render.png", "layer_segregation.csv", "layer_strip.png",
                                             "layer_surface_profile.csv", "patches.csv", "patches.png", "signal.csv",
                                             "signal.png", "size_classes.csv", "summary.json"}));
  // signal.csv: one row per sample of the analysed signal, with the blade's front face.
  {
    const std::string sig = read_text(out / "signal.csv");
    EXPECT_EQ(sig.substr(0, sig.find('\n')), "time,force,baseline,blade_front_x");
    EXPECT_EQ(static_cast<std::size_t>(std::count(sig.begin(), sig.end(), '\n')), run.analysis.time.size() + 1);
    const std::string cols = read_text(out / "layer_columns.csv");
    EXPECT_EQ(static_cast<std::size_t>(std::count(cols.begin(), cols.end(), '\n')),
              run.layer.layer->column_empty.size() + 1);
  }

  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["schema"], "jamscope.summary/1");
  EXPECT_EQ(s["input"], *dump_);
  ASSERT_TRUE(s["notes"].is_array());
  for (const char* k : {"schema", "input", "notes", "case", "jamming", "layer", "correlation"}) EXPECT_TRUE(s.contains(k)) << k;
  for (const char* k : {"gap_height", "blade_speed", "blade_thickness", "base_type", "d90"}) EXPECT_TRUE(s["case"].contains(k)) << k;
  EXPECT_DOUBLE_EQ(s["case"]["gap_height"].get<double>(), gap);
  EXPECT_EQ(s["case"]["base_type"], "rough");
  const json& j = s["jamming"];
  for (const char* k : {"signal", "short_count", "long_count", "events"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["signal"], "base_force_z");
  EXPECT_EQ(j["short_count"], 3);
  EXPECT_EQ(j["long_count"], 1);
  ASSERT_EQ(j["events"].size(), 4u);
  std::size_t cluster_particles = 0;
  for (const json& e : j["events"]) {
    for (const char* k : {"t_start", "t_peak", "t_end", "duration", "peak_force", "prominence", "class", "x_layer", "clusters"})
      EXPECT_TRUE(e.contains(k)) << k;
    EXPECT_TRUE(e["x_layer"].is_number());
    // The footprint: the blade's bottom face from t_start to t_end, its rear at x_layer - U (t_peak - t_start).
    ASSERT_TRUE(e["footprint"].is_object());
    EXPECT_LE(e["footprint"]["x_start"].get<double>(), e["x_layer"].get<double>() + 1e-12);
    EXPECT_GT(e["footprint"]["x_end"].get<double>(), e["x_layer"].get<double>());
    ASSERT_TRUE(e["clusters"].is_array());
    double previous = std::numeric_limits<double>::infinity();
    for (const json& c : e["clusters"]) {
      for (const char* k : {"particle_ids", "diameters", "size_ratio", "largest_to_gap", "angle_from_vertical_deg",
                            "max_contact_force", "persistent", "bottleneck_force"})
        EXPECT_TRUE(c.contains(k)) << k;
      // The primary chain first: bottlenecks never increase down the list.
      EXPECT_LE(c["bottleneck_force"].get<double>(), previous);
      previous = c["bottleneck_force"].get<double>();
      cluster_particles += c["particle_ids"].size();
    }
  }
  EXPECT_EQ(j["events"][2]["class"], "long");
  EXPECT_EQ(j["events"][2]["clusters"][0]["particle_ids"], json::array({id_long_small, id_long_large}));
  EXPECT_EQ(j["events"][2]["clusters"][0]["persistent"], true);
  // The side views (Fig. 7): the strongest events with clusters, each with its chain marked.
  ASSERT_FALSE(run.cluster_views.empty());
  for (const auto& v : run.cluster_views) {
    const auto& c = (*run.analysis.events[v.event].clusters)[v.cluster];
    EXPECT_EQ(static_cast<std::size_t>(std::count(v.in_chain.begin(), v.in_chain.end(), true)), c.particle_ids.size());
    EXPECT_NEAR(v.blade_bottom_z - v.base_top_z, gap, 1e-12);
  }
  // The layer of the synthetic dump is judged (analysis/layer has its own
  // tests with known answers): every key is there and the region is the dump's.
  for (const char* k : {"x_min", "x_max", "width", "empty_area_fraction", "empty_area_fraction_exact", "patch_count",
                        "particle_count", "phi", "d10", "d50", "d90", "d_max", "heap_d50", "heap_d90"})
    ASSERT_TRUE(s["layer"].contains(k)) << k;
  EXPECT_DOUBLE_EQ(s["layer"]["x_min"].get<double>(), 5.0e-4);
  EXPECT_DOUBLE_EQ(s["layer"]["x_max"].get<double>(), 1.5e-3);
  EXPECT_NEAR(s["layer"]["empty_area_fraction"].get<double>(), s["layer"]["empty_area_fraction_exact"].get<double>(),
              2e-3);
  EXPECT_TRUE(s["layer"]["heap_d90"].is_number());
  for (const char* k : {"method", "statistic", "p_value"}) ASSERT_TRUE(s["correlation"].contains(k)) << k;
  // The parameters used, defaults and the values the data decided.
  const json& par = s["parameters"];
  EXPECT_EQ(par["signal"], "base_force_z");
  EXPECT_DOUBLE_EQ(par["events"]["short_long_boundary"].get<double>(), 5e-3);
  EXPECT_TRUE(par["events"]["min_height"].is_null());
  EXPECT_NEAR(par["resolved"]["noise"].get<double>(), sigma, 0.1 * sigma);
  EXPECT_EQ(par["resolved"]["baseline_window"], 1001);
  EXPECT_EQ(par["resolved"]["threshold_scale"], "signal");
  EXPECT_EQ(par["invocation"]["test"], true);

  // events.csv: a header and one row per event; clusters.csv: one row per chain particle.
  const auto ev_lines = lines_of(read_text(out / "events.csv"));
  ASSERT_EQ(ev_lines.size(), 1u + 4u);
  EXPECT_EQ(ev_lines[0].rfind("event,class,t_start,t_peak,t_end,duration,peak_force", 0), 0u);
  EXPECT_EQ(ev_lines[3].rfind("2,long,", 0), 0u);
  const auto cl_lines = lines_of(read_text(out / "clusters.csv"));
  ASSERT_EQ(cl_lines.size(), 1u + cluster_particles);
  ASSERT_EQ(cluster_particles, 4u);
  EXPECT_TRUE(contains(cl_lines[3], ",long,") && contains(cl_lines[3], ",12,"));

  // signal.png: a PNG of the asked size.
  const std::string png = read_text(out / "signal.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(png[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(png[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 1200u);
  EXPECT_EQ(be32(20), 900u);

  // For the docs and a CLI timing: keep the dump and the figure where asked.
  if (const char* keep = std::getenv("JAMSCOPE_ANALYSE_KEEP")) {
    fs::create_directories(keep);
    fs::copy_file(*dump_, fs::path(keep) / "case.h5", fs::copy_options::overwrite_existing);
    fs::copy_file(out / "signal.png", fs::path(keep) / "signal.png", fs::copy_options::overwrite_existing);
    jam::pipeline::signal_figure(run.analysis, 960, 720).save_png((fs::path(keep) / "signal-small.png").string());
  }
}

TEST_F(Jamming, TheJamScaleIsNamedInTheSummary) {
  // One sigma given from outside (the study scale) and an absolute height are told apart
  // from each signal's own noise, so a pool can say which scale its jams were judged on.
  AnalysisParams given;
  given.events.noise = 2e-4;
  AnalysisParams absolute;
  absolute.events.min_height = 3e-3;
  for (const auto& [params, name] : {std::pair{given, "given_sigma"}, std::pair{absolute, "absolute"}}) {
    const fs::path out = *dir_ / name;
    jam::pipeline::analyse_to_directory(*dump_, out, params, {});
    const json s = json::parse(read_text(out / "summary.json"));
    EXPECT_EQ(s["parameters"]["resolved"]["threshold_scale"], name);
    if (params.events.noise) {
      EXPECT_DOUBLE_EQ(s["parameters"]["resolved"]["noise"].get<double>(), 2e-4);
    }
    if (params.events.min_height) {
      EXPECT_DOUBLE_EQ(s["parameters"]["resolved"]["min_height"].get<double>(), 3e-3);
    }
  }
}

TEST_F(Jamming, RerunReplacesTheOutputs) {
  const fs::path out = *dir_ / "rerun";
  jam::pipeline::analyse_to_directory(*dump_, out, AnalysisParams{});
  AnalysisParams p;
  p.signal = Signal::blade_force_x;
  jam::pipeline::analyse_to_directory(*dump_, out, p);
  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["jamming"]["signal"], "blade_force_x");
  EXPECT_EQ(lines_of(read_text(out / "events.csv")).size(), 1u + 2u);
}

// ---------------------------------------------------------------- missing groups

TEST(JammingMissing, NoContactsGivesNullClustersAndANote) {
  const jam::testing::ScratchDir scratch("analyse_no_contacts");
  const fs::path& dir = scratch.path();
  const std::string path = (dir / "nc.h5").string();
  jam::testdump::Truth t = make_case({.contacts = false});
  jam::testdump::Writer(path, t).write_all();
  const jam::pipeline::AnalyseRun run = jam::pipeline::analyse_to_directory(path, dir / "out", AnalysisParams{});
  const JammingAnalysis& a = run.analysis;
  ASSERT_EQ(a.events.size(), 4u);
  EXPECT_FALSE(a.clusters_computed);
  for (const auto& ev : a.events) {
    EXPECT_FALSE(ev.clusters.has_value());
    EXPECT_TRUE(ev.x_layer.has_value());
  }
  EXPECT_TRUE(any_note(a.notes, "no contact frames: jammed clusters not computed"));
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  for (const json& e : s["jamming"]["events"]) EXPECT_TRUE(e["clusters"].is_null());
  EXPECT_EQ(lines_of(read_text(dir / "out" / "clusters.csv")).size(), 1u);  // the header
}

TEST(JammingMissing, NoTimeseriesGivesNullJammingOrAnErrorWhenAskedFor) {
  const jam::testing::ScratchDir scratch("analyse_no_timeseries");
  const fs::path& dir = scratch.path();
  const std::string path = (dir / "nt.h5").string();
  jam::testdump::Truth t = make_case({.contacts = false, .timeseries = false});
  jam::testdump::Writer(path, t).write_all();

  const jam::pipeline::AnalyseRun run = jam::pipeline::analyse_to_directory(path, dir / "out", AnalysisParams{});
  EXPECT_FALSE(run.analysis.signal_available);
  EXPECT_TRUE(any_note(run.analysis.notes, "no /timeseries group"));
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_TRUE(s["jamming"]["events"].is_null());
  EXPECT_TRUE(s["jamming"]["short_count"].is_null());
  EXPECT_EQ(s["jamming"]["signal"], "base_force_z");
  EXPECT_TRUE(run.files.signal_plot.empty());

  AnalysisParams p;
  p.require_signal = true;
  const std::string msg = io_error_of([&] { jam::pipeline::analyse_to_directory(path, dir / "asked", p); });
  EXPECT_TRUE(contains(msg, path)) << msg;
  EXPECT_TRUE(contains(msg, "/timeseries/base_force/value")) << msg;
  EXPECT_FALSE(fs::exists(dir / "asked" / "summary.json"));
}

// ---------------------------------------------------------------- bad input

TEST(JammingBadInput, NotHdf5NamesTheFileAndWritesNothing) {
  const jam::testing::ScratchDir scratch("analyse_not_hdf5");
  const fs::path& dir = scratch.path();
  const std::string path = (dir / "notes.txt").string();
  std::ofstream(path) << "this is not a dump\n";
  const std::string msg = io_error_of([&] { jam::pipeline::analyse_to_directory(path, dir / "out", AnalysisParams{}); });
  EXPECT_TRUE(contains(msg, path)) << msg;
  EXPECT_TRUE(contains(msg, "HDF5")) << msg;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
}

TEST(JammingBadInput, NanInTheSignalNamesTheFileAndDatasetAndWritesNothing) {
  const jam::testing::ScratchDir scratch("analyse_nan");
  const fs::path& dir = scratch.path();
  const std::string path = (dir / "nan.h5").string();
  jam::testdump::Truth t = make_case({.contacts = false, .nan_in_base_force = true});
  jam::testdump::Writer(path, t).write_all();
  const std::string msg = io_error_of([&] { jam::pipeline::analyse_to_directory(path, dir / "out", AnalysisParams{}); });
  EXPECT_TRUE(contains(msg, path)) << msg;
  EXPECT_TRUE(contains(msg, "/timeseries/base_force/value")) << msg;
  EXPECT_TRUE(contains(msg, "row 1234")) << msg;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
}

// A dump that stores the base's force on the particles (+z under load) is
// not silently read as "no jams": a note names the dataset, the sign the
// analysis expects and the option that flips it; with it, the planted jams.
TEST(JammingBadInput, SignalOfTheOtherSignIsNamedAndCanBeFlipped) {
  const jam::testing::ScratchDir scratch("analyse_flipped");
  const std::string path = (scratch.path() / "flipped.h5").string();
  jam::testdump::Truth t = make_case({.contacts = false, .flip_base_force = true});
  jam::testdump::Writer(path, t).write_all();
  const jam::dump::Dump d = jam::dump::open_dump(path);
  const JammingAnalysis a = jam::jamming::analyse_jamming(d, AnalysisParams{});
  bool named = false;
  for (const std::string& n : a.notes)
    named = named || (contains(n, "/timeseries/base_force/value") && contains(n, "mostly negative") &&
                      contains(n, "--signal-sign -1"));
  EXPECT_TRUE(named) << "no note on the sign";
  AnalysisParams flipped;
  flipped.signal_sign = -1;
  const JammingAnalysis b = jam::jamming::analyse_jamming(d, flipped);
  EXPECT_EQ(b.events.size(), k_planted.size());
  EXPECT_EQ(b.count(JamClass::long_jam), 1u);
  for (const std::string& n : b.notes) EXPECT_FALSE(contains(n, "mostly negative")) << n;
  // The option takes 1 or -1 only.
  AnalysisParams bad;
  bad.signal_sign = 2;
  EXPECT_FALSE(jam::pipeline::check_params(bad).empty());
}

TEST(JammingBadInput, UnwritableOutputFolderIsAnIoError) {
  const jam::testing::ScratchDir scratch("analyse_unwritable");
  const fs::path& dir = scratch.path();
  std::ofstream(dir / "taken") << "a file, not a folder\n";
  JammingAnalysis a;  // an empty analysis is enough to write
  const std::string msg = io_error_of([&] { jam::pipeline::write_outputs(a, {}, dir / "taken"); });
  EXPECT_TRUE(contains(msg, (dir / "taken").string())) << msg;
}

// ---------------------------------------------------------------- parameters

TEST(JammingParameters, EchoReadsBackAndLaterSourcesWin) {
  AnalysisParams p;
  p.signal = Signal::blade_force_x;
  p.events.baseline_span = 0.2;
  p.events.min_prominence = 3e-3;
  p.events.noise_estimate = jam::signal::NoiseEstimate::difference_mad;
  p.events.long_min_duration = 8e-3;
  p.clusters.min_persistent_frames = 3;
  p.clusters.strong_force = 1e-3;
  const json echo = jam::pipeline::parameters_json(p);
  AnalysisParams back;
  jam::pipeline::apply_parameters(back, echo, "echo");
  EXPECT_EQ(jam::pipeline::parameters_json(back), echo);

  // A config, then the command line over it.
  AnalysisParams q;
  jam::pipeline::apply_parameters(q, json::parse(R"({"events": {"short_long_boundary": 0.01, "prominence_sigmas": 6}})"),
                                 "analyse.toml");
  jam::pipeline::apply_parameters(q, json::parse(R"({"events": {"short_long_boundary": 0.007}})"), "command line");
  EXPECT_DOUBLE_EQ(q.events.long_min_duration, 0.007);
  EXPECT_DOUBLE_EQ(q.events.prominence_sigmas, 6.0);
  // null restores the data-derived default.
  jam::pipeline::apply_parameters(back, json::parse(R"({"events": {"min_prominence": null}})"), "x");
  EXPECT_FALSE(back.events.min_prominence.has_value());
}

TEST(JammingParameters, ProblemsNameTheSourceAndTheKey) {
  auto message = [](const char* text) -> std::string {
    AnalysisParams p;
    try {
      jam::pipeline::apply_parameters(p, json::parse(text), "analyse.toml");
    } catch (const jam::ConfigError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_TRUE(contains(message(R"({"events": {"baseline_spam": 0.1}})"), "analyse.toml: events.baseline_spam: unknown key"));
  EXPECT_TRUE(contains(message(R"({"events": {"baseline_span": "long"}})"), "analyse.toml: events.baseline_span: expected a number"));
  EXPECT_TRUE(contains(message(R"({"events": {"baseline_span": -1}})"), "analyse.toml: events.baseline_span: must be"));
  EXPECT_TRUE(contains(message(R"({"signal": "base_force_y"})"), "analyse.toml: signal: expected \"base_force_z\""));
  EXPECT_TRUE(contains(message(R"({"clusters": {"min_jaccard": 1.5}})"), "analyse.toml: clusters.min_jaccard: must be in (0, 1]"));
  EXPECT_TRUE(contains(message(R"({"clusters": {"min_persistent_frames": 2.5}})"), "clusters.min_persistent_frames: expected an integer"));
  EXPECT_TRUE(contains(message(R"({"bogus": {"x": 1}})"), "analyse.toml: bogus: unknown table"));
  EXPECT_TRUE(contains(message(R"({"layer": {"x": 1}})"), "analyse.toml: layer.x: unknown key"));
  EXPECT_TRUE(contains(message(R"({"layer": {"pixel_size": -1e-6}})"), "analyse.toml: layer.pixel_size: must be"));
  EXPECT_TRUE(contains(message(R"({"correlation": {"window_mode": "before"}})"),
                       "analyse.toml: correlation.window_mode: expected \"footprint\" or \"after_peak\""));
  AnalysisParams w;
  jam::pipeline::apply_parameters(w, json::parse(R"({"correlation": {"window_mode": "after_peak"}})"), "x");
  EXPECT_EQ(w.correlation.mode, jam::jam_layer::WindowMode::after_peak);
  EXPECT_EQ(jam::pipeline::parameters_json(w)["correlation"]["window_mode"], "after_peak");
  EXPECT_TRUE(jam::pipeline::check_params(AnalysisParams{}).empty());
}

TEST(JammingBladePath, FromParametersAtConstantSpeed) {
  jam::dump::Parameters p;
  p.blade_start_x = 1e-3;
  p.blade_speed = 0.08;
  p.motion_start_time = 0.025;
  p.base_top_z = 1e-5;
  p.gap_height = 4e-4;
  std::vector<std::string> notes;
  const auto path = jam::jamming::blade_path(nullptr, p, notes);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->source, jam::jamming::BladePath::Source::parameters);
  EXPECT_DOUBLE_EQ(path->front_x(0.01), 1e-3);                 // before the motion: at the start
  EXPECT_DOUBLE_EQ(path->front_x(0.325), 1e-3 + 0.08 * 0.3);  // x = x0 + U (t - t0)
  EXPECT_DOUBLE_EQ(path->bottom_z_at(0.3), 1e-5 + 4e-4);
  EXPECT_TRUE(any_note(notes, "acceleration"));

  jam::dump::Parameters none;
  notes.clear();
  EXPECT_FALSE(jam::jamming::blade_path(nullptr, none, notes).has_value());
  EXPECT_TRUE(any_note(notes, "blade_start_x"));
}

// ---------------------------------------------------------------- plot module

TEST(Plot, NiceTicks) {
  using jam::plot::nice_ticks;
  EXPECT_EQ(nice_ticks(0.0, 0.5, 6), (std::vector<double>{0.0, 0.1, 2 * 0.1, 3 * 0.1, 4 * 0.1, 5 * 0.1}));
  EXPECT_EQ(nice_ticks(0.0, 1.0, 4), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_EQ(nice_ticks(-3.0, 7.0, 5), (std::vector<double>{-2.0, 0.0, 2.0, 4.0, 6.0}));
  EXPECT_EQ(nice_ticks(298.3, 311.7, 6), (std::vector<double>{300.0, 302.5, 305.0, 307.5, 310.0}));
  const auto t = nice_ticks(0.1, 0.7, 6);  // k * step, not accumulated sums
  EXPECT_EQ(t.front(), 0.1);
  EXPECT_EQ(t[2], 3 * 0.1);
  EXPECT_EQ(nice_ticks(5.0, 5.0).size(), 5u);  // a degenerate range still gets ticks
  EXPECT_EQ(jam::plot::format_tick(0.25, 0.25), "0.25");
  EXPECT_EQ(jam::plot::format_tick(305.0, 2.5), "305.0");
  EXPECT_EQ(jam::plot::format_tick(20.0, 5.0), "20");
  EXPECT_EQ(jam::plot::format_tick(0.0, 0.1), "0");
}

TEST(Plot, WritesAPngAtomically) {
  using namespace jam::plot;
  const jam::testing::ScratchDir scratch("analyse_plot");
  const fs::path& dir = scratch.path();
  Figure fig(400, 300);
  fig.title("test");
  Axes& ax = fig.add_axes();
  const std::vector<double> x{0, 1, 2, 3, std::nan(""), 5, 6}, y{0, 1, 0, 1, 0, 1e9, 0};
  ax.plot(x, y, {palette::blue, 2, Dash::dashed}, "line");
  ax.xspan(1.5, 2.5, {palette::vermillion, 0.3, std::nullopt}, "span");
  ax.scatter(std::vector<double>{1, 3}, std::vector<double>{1, 1}, {MarkerShape::triangle_down, palette::black, 8, true}, "peaks");
  ax.ylim(-0.5, 1.5).xlabel("t [ms]").ylabel("F [mN]").legend(Corner::upper_left);
  const fs::path png = dir / "f.png";
  fig.save_png(png.string());
  const std::string bytes = read_text(png);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);  // no temporary left
  EXPECT_THROW(fig.save_png((dir / "missing" / "f.png").string()), jam::IoError);
  EXPECT_THROW(ax.plot(std::vector<double>{1, 2}, std::vector<double>{1}, {}), std::invalid_argument);
}

}  // namespace test_jamming_analysis
