// The dump reader against synthetic dumps of known content: every dataset round-trips
// bit for bit, optional groups may be missing (notes, not errors), every bad input is an
// IoError that names the file, the dataset and the expectation, and a file left behind by
// a writer that died (copied after a flush, or truncated) opens with what was flushed or
// fails cleanly. Also the HDF5 layer's own contract and the read speed on a run-sized dump.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/schema.hpp"
#include "sim/schema/schema_check.hpp"
#include "tests/support/synthetic_dump.hpp"
#include "tests/support/test_helpers.hpp"
#include "tests/fuzz/read_whole_dump.hpp"

namespace test_dump_reader {

namespace fs = std::filesystem;
namespace sc = jam::schema;
using jam::testdump::Break;
using jam::testdump::Options;
using jam::testdump::Truth;

// A fresh folder per test, removed afterwards.
class DumpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = fs::temp_directory_path() / ("jamscope_dump_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

using jam::testing::io_error_of;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_note_contains(const jam::dump::Dump& d, const std::string& part) {
  for (const auto& n : d.notes()) {
    if (contains(n, part)) return true;
  }
  return false;
}

jam::network::Vec3 row3(const std::vector<double>& v, std::size_t r) {
  return {v[3 * r], v[3 * r + 1], v[3 * r + 2]};
}

// ------------------------------------------------------------------ round trip

TEST_F(DumpTest, EveryDatasetRoundTripsExactly) {
  Options o;
  o.config_bytes = 100000;  // beyond the 64 KiB of a compact attribute
  o.observables = true;
  const std::string path = file("run.h5");
  const Truth t = jam::testdump::write_synthetic(path, o);

  const auto d = jam::dump::open_dump(path);
  EXPECT_EQ(d.path(), path);
  EXPECT_TRUE(d.has().contacts);
  EXPECT_TRUE(d.has().timeseries);
  EXPECT_TRUE(d.has().parameters);
  EXPECT_TRUE(d.has().observables);
  EXPECT_FALSE(any_note_contains(d, "no /"));

  // Particles: every occupied slot of every frame, empty slots (NaN positions) skipped.
  ASSERT_EQ(d.slot_count(), o.slots);
  ASSERT_EQ(d.particle_frame_count(), o.particle_frames);
  EXPECT_EQ(d.particle_times(), t.particle_times);
  EXPECT_EQ(d.particle_steps(), t.particle_steps);
  for (std::size_t k = 0; k < o.particle_frames; ++k) {
    const auto f = d.read_particle_frame(k);
    EXPECT_EQ(f.index, k);
    EXPECT_EQ(f.time, t.particle_times[k]);
    EXPECT_EQ(f.step, t.particle_steps[k]);
    std::size_t i = 0;
    for (std::size_t s = 0; s < o.slots; ++s) {
      if (t.ids[k][s] == sc::empty_slot_id) continue;
      ASSERT_LT(i, f.size());
      EXPECT_EQ(f.slot[i], s);
      EXPECT_EQ(f.id[i], t.ids[k][s]);
      EXPECT_EQ(f.position[i], row3(t.position[k], s));
      EXPECT_EQ(f.velocity[i], row3(t.velocity[k], s));
      EXPECT_EQ(f.angular_velocity[i], row3(t.angular_velocity[k], s));
      EXPECT_EQ(f.radius[i], t.radius[s]);
      EXPECT_EQ(f.species[i], t.species[s]);
      ++i;
    }
    EXPECT_EQ(i, f.size());
    EXPECT_EQ(f.size(), k == 0 ? o.slots : o.slots - 1);
    EXPECT_EQ(f.box_edges, row3(t.edges, 0));
    EXPECT_EQ(f.box_origin, row3(t.origin, 0));
    EXPECT_EQ(f.period, (jam::network::Vec3{0.0, t.edges[1], 0.0}));
  }

  // Contacts: CSR frames, including an empty one.
  ASSERT_EQ(d.contact_frame_count(), o.contact_frames);
  EXPECT_EQ(d.contact_times(), t.contact_times);
  EXPECT_EQ(d.contact_steps(), t.contact_steps);
  EXPECT_EQ(d.contact_count(1), 0u);
  for (std::size_t j = 0; j < o.contact_frames; ++j) {
    const auto f = d.read_contact_frame(j);
    EXPECT_EQ(f.time, t.contact_times[j]);
    const auto b = static_cast<std::size_t>(t.offsets[j]);
    ASSERT_EQ(f.contacts.size(), static_cast<std::size_t>(t.offsets[j + 1]) - b);
    ASSERT_EQ(d.contact_count(j), f.contacts.size());
    for (std::size_t i = 0; i < f.contacts.size(); ++i) {
      const auto& c = f.contacts[i];
      EXPECT_EQ(c.id_a, t.pair[2 * (b + i)]);
      EXPECT_EQ(c.id_b, t.pair[2 * (b + i) + 1]);
      EXPECT_EQ(c.normal_force, row3(t.normal_force, b + i));
      EXPECT_EQ(c.tangential_force, row3(t.tangential_force, b + i));
      EXPECT_EQ(c.point, row3(t.point, b + i));
      EXPECT_EQ(c.overlap, t.overlap[b + i]);
    }
  }

  // Timeseries.
  const auto ts = d.read_timeseries();
  ASSERT_EQ(ts.size(), o.samples);
  EXPECT_EQ(ts.time, t.sample_times);
  EXPECT_EQ(ts.step, t.sample_steps);
  for (std::size_t i = 0; i < o.samples; ++i) {
    EXPECT_EQ(ts.base_force[i], row3(t.base_force, i));
    EXPECT_EQ(ts.blade_force[i], row3(t.blade_force, i));
    EXPECT_EQ(ts.blade_position[i], row3(t.blade_position, i));
  }

  // Parameters, all of them, and the wall names.
  const auto& p = d.parameters();
  EXPECT_EQ(p.gap_height, 1.0e-4);
  EXPECT_EQ(p.blade_speed, 5.0e-3);
  EXPECT_EQ(p.blade_thickness, 2.0e-4);
  EXPECT_EQ(p.lift_start_time, 0.001);
  EXPECT_EQ(p.motion_start_time, 0.002);
  EXPECT_EQ(p.blade_start_x, 1.0e-4);
  EXPECT_EQ(p.base_type, std::string("rough"));
  EXPECT_EQ(p.base_top_z, 0.0);
  EXPECT_EQ(p.base_roughness_ra, 3.0e-6);
  EXPECT_EQ(p.layer_x_min, 5.0e-4);
  EXPECT_EQ(p.layer_x_max, 1.5e-3);
  EXPECT_EQ(p.d90, 6.5e-5);
  EXPECT_EQ(p.surface_energy, 0.008);
  EXPECT_EQ(p.surface_energy_convention, std::string("edem"));
  EXPECT_EQ(p.time_step, 1e-5);
  EXPECT_EQ(p.seed, 42);
  ASSERT_TRUE(p.config.has_value());
  EXPECT_EQ(*p.config, t.config);
  EXPECT_GE(p.config->size(), 100000u);
  const std::map<std::int64_t, std::string> walls{{-1, "base"}, {-2, "blade"}, {-3, "side"}};
  EXPECT_EQ(p.walls, walls);
}

TEST_F(DumpTest, ContactFrameTakesParticlesOfTheNearestFrameAndThePeriodicY) {
  const std::string path = file("run.h5");
  const Truth t = jam::testdump::write_synthetic(path);
  const auto d = jam::dump::open_dump(path);
  // Contact frames at 0, 4, 8, 12, 16 ms; particle frames at 0, 10, 20 ms.
  const std::size_t expected_frame[] = {0, 0, 1, 1, 2};
  for (std::size_t j = 0; j < d.contact_frame_count(); ++j) {
    EXPECT_EQ(d.particle_frame_for_contact_frame(j), expected_frame[j]) << "contact frame " << j;
    const auto cf = d.read_contact_frame(j);
    const auto pf = d.read_particle_frame(expected_frame[j]);
    ASSERT_EQ(cf.particles.size(), pf.size());
    for (std::size_t i = 0; i < pf.size(); ++i) {
      EXPECT_EQ(cf.particles[i].id, pf.id[i]);
      EXPECT_EQ(cf.particles[i].position, pf.position[i]);
      EXPECT_EQ(cf.particles[i].radius, pf.radius[i]);
    }
    EXPECT_EQ(cf.period, (jam::network::Vec3{0.0, t.edges[1], 0.0}));
    // The analyses can look every particle of a contact up.
    const jam::network::ParticleLookup lookup(cf.particles);
    for (const auto& c : cf.contacts) {
      EXPECT_NE(lookup.find(c.id_a), nullptr);
      if (!c.with_wall()) {
        EXPECT_NE(lookup.find(c.id_b), nullptr);
      }
    }
  }
  EXPECT_TRUE(any_note_contains(d, "nearest in time"));
  EXPECT_EQ(d.nearest_particle_frame(0.0149), 1u);
  EXPECT_EQ(d.nearest_particle_frame(0.0151), 2u);
  EXPECT_EQ(d.nearest_particle_frame(-1.0), 0u);
  EXPECT_THROW(d.read_particle_frame(3), std::out_of_range);
  EXPECT_THROW(d.read_contact_frame(5), std::out_of_range);
}

TEST_F(DumpTest, BatchReadOfContactFramesEqualsFrameByFrame) {
  const std::string path = file("run.h5");
  jam::testdump::write_synthetic(path);
  const auto d = jam::dump::open_dump(path);
  const auto batch = d.read_contact_frames(1, 4);
  ASSERT_EQ(batch.size(), 4u);
  for (std::size_t j = 0; j < batch.size(); ++j) {
    const auto one = d.read_contact_frame(1 + j);
    EXPECT_EQ(batch[j].time, one.time);
    ASSERT_EQ(batch[j].contacts.size(), one.contacts.size());
    for (std::size_t i = 0; i < one.contacts.size(); ++i) {
      EXPECT_EQ(batch[j].contacts[i].id_a, one.contacts[i].id_a);
      EXPECT_EQ(batch[j].contacts[i].normal_force, one.contacts[i].normal_force);
      EXPECT_EQ(batch[j].contacts[i].overlap, one.contacts[i].overlap);
    }
    EXPECT_EQ(batch[j].particles.size(), one.particles.size());
  }
  EXPECT_TRUE(d.read_contact_frames(5, 0).empty());
  EXPECT_THROW(d.read_contact_frames(3, 3), std::out_of_range);
}

// The reader's single-precision tolerance: velocities may be float32 (converted, noted);
// positions may not.
TEST_F(DumpTest, Float32VelocitiesAreReadAndNoted) {
  Options o;
  o.float32_velocities = true;
  const std::string path = file("run.h5");
  const Truth t = jam::testdump::write_synthetic(path, o);
  const auto d = jam::dump::open_dump(path);
  EXPECT_TRUE(any_note_contains(d, "/particles/grains/velocity/value is stored as float32"));
  const auto f = d.read_particle_frame(0);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(f.velocity[1][c], static_cast<double>(static_cast<float>(t.velocity[0][3 + c])));
  }
  EXPECT_EQ(f.position[1], row3(t.position[0], 1));  // still float64, exact

  const std::string p32 = file("float32_positions.h5");
  {
    auto w = jam::h5::File::create(p32);
    w.create_extendible("/particles/grains/position/value", jam::h5::Type::float32, {2, 3});
  }
  const auto report = sc::check_dump(p32);
  bool found = false;
  for (const auto& m : report.messages()) {
    found = found || contains(m,
                              "/particles/grains/position/value: expected a float64 dataset of "
                              "shape [T, N, 3], got a float32 dataset");
  }
  EXPECT_TRUE(found);
}

// ------------------------------------------------------------------ optional groups

TEST_F(DumpTest, MissingOptionalGroupsGiveNotesNotErrors) {
  struct Case {
    const char* name;
    bool contacts, timeseries, parameters;
    const char* note;
  };
  const Case cases[] = {{"no_contacts", false, true, true, "no /contacts group"},
                        {"no_timeseries", true, false, true, "no /timeseries group"},
                        {"no_parameters", true, true, false, "no /parameters group"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    Options o;
    o.contacts = c.contacts;
    o.timeseries = c.timeseries;
    o.parameters = c.parameters;
    const std::string path = file(std::string(c.name) + ".h5");
    jam::testdump::write_synthetic(path, o);
    const auto d = jam::dump::open_dump(path);
    EXPECT_EQ(d.has().contacts, c.contacts);
    EXPECT_EQ(d.has().timeseries, c.timeseries);
    EXPECT_EQ(d.has().parameters, c.parameters);
    EXPECT_FALSE(d.has().observables);
    EXPECT_TRUE(any_note_contains(d, c.note));
    EXPECT_EQ(d.particle_frame_count(), 3u);
    if (!c.contacts) {
      EXPECT_EQ(d.contact_frame_count(), 0u);
      EXPECT_TRUE(any_note_contains(d, "jammed clusters"));
    }
    if (!c.timeseries) {
      const std::string msg = io_error_of([&] { d.read_timeseries(); });
      EXPECT_TRUE(contains(msg, path)) << msg;
      EXPECT_TRUE(contains(msg, "/timeseries")) << msg;
      EXPECT_TRUE(contains(msg, "jamming events") || any_note_contains(d, "jamming events"));
    }
    if (!c.parameters) {
      EXPECT_FALSE(d.parameters().gap_height.has_value());
      EXPECT_TRUE(any_note_contains(d, "largest_to_gap"));
      // The schema's two walls are known even without /parameters/walls.
      EXPECT_EQ(d.parameters().walls.at(-1), "base");
      EXPECT_EQ(d.parameters().walls.at(-2), "blade");
    }
  }
}

TEST_F(DumpTest, MissingParameterAttributesAreListedInANote) {
  Options o;
  o.all_parameters = false;
  const std::string path = file("run.h5");
  jam::testdump::write_synthetic(path, o);
  const auto d = jam::dump::open_dump(path);
  EXPECT_FALSE(d.parameters().d90.has_value());
  EXPECT_FALSE(d.parameters().seed.has_value());
  EXPECT_TRUE(d.parameters().gap_height.has_value());
  EXPECT_TRUE(any_note_contains(d, "/parameters lacks d90, seed"));
}

TEST_F(DumpTest, AFileWithoutAnyOptionalGroupOpens) {
  Options o;
  o.contacts = o.timeseries = o.parameters = false;
  const std::string path = file("bare.h5");
  jam::testdump::write_synthetic(path, o);
  const auto report = sc::check_dump(path);
  EXPECT_TRUE(report.ok());
  EXPECT_TRUE(report.optional_groups().empty());
  const auto d = jam::dump::open_dump(path);
  EXPECT_EQ(d.notes().size(), 3u);
}

// ------------------------------------------------------------------ bad input

struct BadCase {
  const char* name;
  Break breaks;
  enum When { at_open, at_timeseries, at_contacts, at_particles } when;
  const char* dataset;      // the object the message must name
  const char* expectation;  // and what it must say was expected
};

class BadDumpTest : public DumpTest, public ::testing::WithParamInterface<BadCase> {};

TEST_P(BadDumpTest, IsAnIoErrorNamingFileDatasetAndExpectation) {
  const BadCase& c = GetParam();
  Options o;
  o.breaks = c.breaks;
  const std::string path = file(std::string(c.name) + ".h5");
  jam::testdump::write_synthetic(path, o);
  const std::string msg = io_error_of([&] {
    const auto d = jam::dump::open_dump(path);
    switch (c.when) {
      case BadCase::at_open:
        break;
      case BadCase::at_timeseries:
        d.read_timeseries();
        break;
      case BadCase::at_contacts:
        d.read_contact_frames(0, d.contact_frame_count());
        break;
      case BadCase::at_particles:
        for (std::size_t k = 0; k < d.particle_frame_count(); ++k) d.read_particle_frame(k);
        break;
    }
  });
  EXPECT_TRUE(contains(msg, path)) << msg;
  EXPECT_TRUE(contains(msg, std::string(c.dataset) + ": expected")) << msg;
  EXPECT_TRUE(contains(msg, c.expectation)) << msg;
  // The schema check sees the structural ones without reading any frame.
  if (c.when == BadCase::at_open) {
    const auto report = sc::check_dump(path);
    ASSERT_FALSE(report.ok());
    EXPECT_EQ(report.problems.front().object, c.dataset);
    EXPECT_THROW(sc::require_valid_dump(path), jam::IoError);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Dump, BadDumpTest,
    ::testing::Values(
        BadCase{"position_unit", Break::position_unit, BadCase::at_open,
                "/particles/grains/position/value", "expected unit \"m\", got unit \"mm\""},
        BadCase{"time_unit", Break::time_unit, BadCase::at_open, "/particles/grains/position/time",
                "expected unit \"s\", got unit \"ms\""},
        BadCase{"blade_force_unit", Break::blade_force_unit, BadCase::at_open,
                "/timeseries/blade_force/value", "expected unit \"N\", got unit \"kN\""},
        BadCase{"velocity_shape", Break::velocity_shape, BadCase::at_open,
                "/particles/grains/velocity/value", "shape [T, N, 3] (T = 3 from"},
        BadCase{"radius_missing", Break::radius_missing, BadCase::at_open,
                "/particles/grains/radius", "missing required dataset"},
        BadCase{"position_value_missing", Break::position_value_missing, BadCase::at_open,
                "/particles/grains/position/value", "missing required dataset"},
        BadCase{"overlap_missing", Break::overlap_missing, BadCase::at_open, "/contacts/overlap",
                "missing required dataset"},
        BadCase{"h5md_version", Break::h5md_version, BadCase::at_open, "/h5md attr version",
                "expected int[2] {1, 1}, got {1, 0}"},
        BadCase{"particle_time_order", Break::particle_time_order, BadCase::at_open,
                "/particles/grains/position/time",
                "strictly increasing times (non-monotonic time)"},
        BadCase{"contact_time_order", Break::contact_time_order, BadCase::at_open, "/contacts/time",
                "got time[2] = 0.004 after time[1] = 0.008"},
        BadCase{"timeseries_time_order", Break::timeseries_time_order, BadCase::at_open,
                "/timeseries/time", "non-monotonic time"},
        BadCase{"timeseries_short", Break::timeseries_short, BadCase::at_open,
                "/timeseries/blade_force/value", "shape [S, 3] (S = 40 from"},
        BadCase{"contact_offset", Break::contact_offset, BadCase::at_open, "/contacts/offset",
                "offset[C] = M"},
        BadCase{"base_type", Break::base_type, BadCase::at_open, "/parameters attr base_type",
                "expected \"rough\" or \"smooth\", got \"bumpy\""},
        BadCase{"base_force_nan", Break::base_force_nan, BadCase::at_timeseries,
                "/timeseries/base_force/value",
                "finite values (NaN/Inf in a signal), got nan at row 7"},
        BadCase{"blade_force_inf", Break::blade_force_inf, BadCase::at_timeseries,
                "/timeseries/blade_force/value", "got inf at row 3 (t = 0.00075 s), x"},
        BadCase{"contact_force_nan", Break::contact_force_nan, BadCase::at_contacts,
                "/contacts/normal_force", "finite values, got nan at row 5 (contact frame 2"},
        BadCase{"position_nan", Break::position_nan, BadCase::at_particles,
                "/particles/grains/position/value",
                "finite values in occupied slots, got nan at frame 1"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

TEST_F(DumpTest, AFileThatIsNotHdf5IsAClearIoError) {
  const std::string path = file("notes.h5");
  std::ofstream(path) << "time,force\n0,1\n";
  const std::string msg = io_error_of([&] { jam::dump::open_dump(path); });
  EXPECT_TRUE(
      contains(msg, path + ": /: expected an HDF5 file, got a file without the HDF5 signature"))
      << msg;
  EXPECT_FALSE(jam::h5::is_hdf5(path));
  const auto report = sc::check_dump(path);  // the report form does not throw
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_EQ(report.problems[0].expected, "an HDF5 file");
}

TEST_F(DumpTest, AMissingOrEmptyFileIsAClearIoError) {
  const std::string missing = file("nope.h5");
  EXPECT_TRUE(contains(io_error_of([&] { jam::dump::open_dump(missing); }),
                       missing + ": /: expected an existing HDF5 file, got no such file"));
  const std::string empty = file("empty.h5");
  std::ofstream{empty};
  EXPECT_TRUE(
      contains(io_error_of([&] { jam::dump::open_dump(empty); }), "an empty file (0 bytes)"));
}

TEST_F(DumpTest, ATruncatedFileIsAClearIoErrorAtEveryCut) {
  const std::string path = file("run.h5");
  jam::testdump::write_synthetic(path);
  const auto size = fs::file_size(path);
  for (const double fraction : {0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99}) {
    const auto cut = static_cast<std::uintmax_t>(fraction * static_cast<double>(size));
    const std::string copy = file("cut_" + std::to_string(cut) + ".h5");
    fs::copy_file(path, copy);
    fs::resize_file(copy, cut);
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(size) + " bytes");
    const std::string msg = io_error_of([&] { jam::dump::open_dump(copy); });
    EXPECT_TRUE(contains(msg, copy + ": /: expected ")) << msg;
    if (cut >= 100) {
      EXPECT_TRUE(contains(msg, "expected a complete HDF5 file, got a truncated file")) << msg;
    }
  }
}

// Damage anywhere in the file (metadata is checksummed, chunks are deflated) is an IoError
// naming the file, or, where the bytes hit unused space or a value that stays finite, a
// file that still reads: never a crash.
TEST_F(DumpTest, CorruptedBytesAreIoErrorsNotCrashes) {
  const std::string path = file("run.h5");
  jam::testdump::write_synthetic(path);
  std::vector<char> bytes(fs::file_size(path));
  std::ifstream(path, std::ios::binary)
      .read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::uint32_t state = 12345;  // a fixed LCG: the same damage on every run
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  std::size_t errors = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<char> damaged = bytes;
    for (int i = 0; i < 4; ++i) damaged[next() % damaged.size()] = static_cast<char>(next() >> 24);
    const std::string copy = file("damaged.h5");
    std::ofstream(copy, std::ios::binary | std::ios::trunc)
        .write(damaged.data(), static_cast<std::streamsize>(damaged.size()));
    try {
      const auto d = jam::dump::open_dump(copy);
      for (std::size_t k = 0; k < d.particle_frame_count(); ++k) d.read_particle_frame(k);
      d.read_contact_frames(0, d.contact_frame_count());
      d.read_timeseries();
    } catch (const jam::IoError& e) {
      ++errors;
      EXPECT_TRUE(contains(e.what(), copy + ": /")) << e.what();
    }
  }
  EXPECT_GT(errors, 50u);  // most damage is found, not read as data
}

// A run killed mid-way: the writer flushed after each particle frame. A copy taken right
// after a flush must open with exactly the frames written so far; a copy taken after
// unflushed writes must open with at least those frames, or fail with an IoError.
TEST_F(DumpTest, AFileLeftByAKilledWriterOpensWithTheFlushedFrames) {
  Options o;
  o.particle_frames = 6;
  o.contact_frames = 10;
  o.samples = 200;
  const Truth t = jam::testdump::make_truth(o);
  const std::string path = file("live.h5");
  const std::string flushed = file("after_flush.h5");
  const std::string unflushed = file("before_flush.h5");
  {
    jam::testdump::Writer w(path, t);
    w.header();
    for (std::size_t k = 0; k < 3; ++k) w.particle_frame(k);
    for (std::size_t j = 0; j < 4; ++j) w.contact_frame(j);
    for (std::size_t i = 0; i < 80; ++i) w.sample(i);
    w.flush();
    fs::copy_file(path, flushed);  // the writer still holds the file open
    for (std::size_t k = 3; k < 6; ++k) w.particle_frame(k);
    for (std::size_t j = 4; j < 10; ++j) w.contact_frame(j);
    for (std::size_t i = 80; i < 200; ++i) w.sample(i);
    fs::copy_file(path, unflushed);
    w.close();
  }
  const auto d = jam::dump::open_dump(flushed);
  EXPECT_EQ(d.particle_frame_count(), 3u);
  EXPECT_EQ(d.contact_frame_count(), 4u);
  EXPECT_EQ(d.read_timeseries().size(), 80u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(d.read_particle_frame(k).position.front(), row3(t.position[k], 0));
  }
  EXPECT_EQ(d.read_contact_frame(3).contacts.size(), d.contact_count(3));

  try {
    const auto u = jam::dump::open_dump(unflushed);
    EXPECT_GE(u.particle_frame_count(), 3u);
    for (std::size_t k = 0; k < u.particle_frame_count(); ++k) u.read_particle_frame(k);
  } catch (const jam::IoError& e) {
    EXPECT_TRUE(contains(e.what(), unflushed)) << e.what();
  }
  // And the finished file has everything.
  EXPECT_EQ(jam::dump::open_dump(path).particle_frame_count(), 6u);
}

TEST_F(DumpTest, TheSchemaCheckListsEveryProblemAndTheOptionalGroups) {
  const std::string good = file("good.h5");
  jam::testdump::write_synthetic(good);
  const auto ok = sc::check_dump(good);
  EXPECT_TRUE(ok.ok()) << (ok.messages().empty() ? "" : ok.messages().front());
  EXPECT_EQ(ok.optional_groups(),
            (std::vector<std::string>{"/contacts", "/timeseries", "/parameters"}));
  EXPECT_EQ(ok.particle_frames, 3u);
  EXPECT_EQ(ok.slots, 6u);
  EXPECT_EQ(ok.contact_frames, 5u);
  EXPECT_EQ(ok.samples, 40u);
  EXPECT_NO_THROW(sc::require_valid_dump(good));

  // Two breaks at once: a unit and a missing dataset are both reported.
  const std::string bad = file("bad.h5");
  {
    auto f = jam::h5::File::create(bad);
    f.create_group("/h5md");
    f.create_group("/particles/grains");
  }
  const auto report = sc::check_dump(bad);
  EXPECT_GT(report.problems.size(), 5u);
  const std::string all = [&] {
    std::string s;
    for (const auto& m : report.messages()) s += m + "\n";
    return s;
  }();
  EXPECT_TRUE(
      contains(all, bad + ": /h5md attr version: expected int[2] {1, 1}, got no such attribute"))
      << all;
  EXPECT_TRUE(
      contains(all, bad + ": /particles/grains/radius: expected a float64 dataset of shape [N]"))
      << all;
  EXPECT_TRUE(contains(all, bad + ": /particles/grains/position: expected a group, got nothing"))
      << all;
  const std::string thrown = io_error_of([&] { sc::require_valid_dump(bad); });
  EXPECT_TRUE(contains(thrown, "problems)")) << thrown;
}

// ------------------------------------------------------------------ the HDF5 layer

TEST_F(DumpTest, H5LayerWritesAndReadsEveryTypeAndSaysWhatWentWrong) {
  const std::string path = file("layer.h5");
  {
    auto f = jam::h5::File::create(path);
    f.create_extendible("/a/f32", jam::h5::Type::float32, {2, 3});
    f.create_extendible("/a/i32", jam::h5::Type::int32, {});
    const std::vector<float> rows(12, 0.5f);
    EXPECT_EQ(f.append("/a/f32", std::span<const float>(rows)), 2u);
    const std::vector<double> more{1, 2, 3, 4, 5, 6};
    EXPECT_EQ(f.append("/a/f32", std::span<const double>(more)), 3u);  // converted to float32
    const std::vector<std::int32_t> ints{7, 8, 9};
    EXPECT_EQ(f.append("/a/i32", std::span<const std::int32_t>(ints)), 3u);
    const std::vector<double> two(2, 1.0);
    EXPECT_TRUE(contains(
        io_error_of([&] { f.append("/a/f32", std::span<const double>(two)); }),
        path + ": /a/f32: expected a positive multiple of the row size 6 values, got 2 values"));
    EXPECT_TRUE(contains(io_error_of([&] { f.append("/a/i32", std::span<const double>(two)); }),
                         "expected integer data for a int32 dataset, got float64"));
    f.write_doubles_attribute("/a", "v", std::vector<double>{1.5, 2.5});
    f.write_ints_attribute("/a", "n", std::vector<std::int64_t>{-1, 3});
    f.write_strings_attribute("/a", "s", {"x", "", "longer one"});
    const std::vector<std::int64_t> fixed{1, 2, 3, 4, 5, 6};
    f.write_dataset("/b", {2, 3}, std::span<const std::int64_t>(fixed));
    EXPECT_TRUE(contains(
        io_error_of([&] { f.write_dataset("/b", {6}, std::span<const std::int64_t>(fixed)); }),
        "/b: expected a new dataset, got an existing object"));
    std::vector<double> big(3 * 30000);  // large enough to be chunked and compressed
    for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::sqrt(static_cast<double>(i));
    f.write_dataset("/big", {3, 30000}, std::span<const double>(big));
    f.close();
    EXPECT_EQ(jam::h5::File::open(path).read_doubles("/big"), big);
  }
  const auto f = jam::h5::File::open(path);
  EXPECT_TRUE(f.exists("/a/f32"));
  EXPECT_FALSE(f.exists("/a/f32/deeper"));
  EXPECT_FALSE(f.exists("/nothing/here"));
  EXPECT_TRUE(f.is_group("/a"));
  EXPECT_TRUE(f.is_dataset("/b"));
  EXPECT_EQ(f.children("/a"), (std::vector<std::string>{"f32", "i32"}));
  EXPECT_EQ(f.dataset_type("/a/f32"), jam::h5::Type::float32);
  EXPECT_EQ(f.shape("/a/f32"), (jam::h5::Shape{3, 2, 3}));
  const auto last = f.read_doubles("/a/f32", 2, 1);
  EXPECT_EQ(last, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(f.read_ints("/a/i32"), (std::vector<std::int64_t>{7, 8, 9}));
  EXPECT_EQ(f.read_ints("/b", 1, 1), (std::vector<std::int64_t>{4, 5, 6}));
  EXPECT_EQ(f.read_doubles_attribute("/a", "v"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(f.read_ints_attribute("/a", "n"), (std::vector<std::int64_t>{-1, 3}));
  EXPECT_EQ(f.read_strings_attribute("/a", "s"), (std::vector<std::string>{"x", "", "longer one"}));
  EXPECT_EQ(f.attribute_names("/a"), (std::vector<std::string>{"n", "s", "v"}));
  EXPECT_TRUE(contains(io_error_of([&] { f.read_ints("/a/f32"); }),
                       path + ": /a/f32: expected an integer dataset, got float32"));
  EXPECT_TRUE(
      contains(io_error_of([&] { f.read_doubles("/a/f32", 2, 2); }), "expected rows within 0..3"));
  EXPECT_TRUE(contains(io_error_of([&] { f.read_double_attribute("/a", "s"); }),
                       "/a attr s: expected a numeric attribute, got a string attribute"));
  EXPECT_TRUE(contains(io_error_of([&] { f.read_double_attribute("/a", "v"); }),
                       "/a attr v: expected a single value, got 2 values"));
  EXPECT_TRUE(contains(io_error_of([&] { f.read_doubles("/missing"); }),
                       "/missing: expected an existing dataset, got no such object"));
  EXPECT_TRUE(
      contains(io_error_of([&] { f.read_doubles("/a"); }), "/a: expected a dataset, got a group"));
  auto ro = jam::h5::File::open(path);
  EXPECT_TRUE(contains(io_error_of([&] { ro.create_group("/c"); }),
                       "/c: expected a file opened for writing, got a file opened read-only"));
  // HDF5 refuses a second, read-write handle on a file this process reads.
  EXPECT_TRUE(contains(io_error_of([&] { jam::h5::File::open(path, jam::h5::Mode::read_write); }),
                       path + ": /: expected a file this process does not already hold open"));
}

// A dump whose writer is still running (another process holds it open for writing): HDF5's
// file lock refuses it, and the message says why. Once the writer closes, it opens.
TEST_F(DumpTest, AFileAWriterStillHoldsIsAClearIoError) {
  const std::string path = file("live.h5");
  int ready[2], done[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(done), 0);
  const Truth t = jam::testdump::make_truth(Options{});
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the writer: no gtest assertions here
    char c = 1;
    {
      jam::testdump::Writer w(path, t);
      w.header();
      w.particle_frame(0);
      w.flush();
      if (::write(ready[1], &c, 1) != 1) ::_exit(1);
      if (::read(done[0], &c, 1) != 1) ::_exit(1);
    }
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const std::string msg = io_error_of([&] { jam::dump::open_dump(path); });
  EXPECT_TRUE(contains(msg, path + ": /: expected a file no other process holds open for writing, "
                                   "got a locked file (a writer may still be running"))
      << msg;
  ASSERT_EQ(::write(done[1], &c, 1), 1);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  for (int fd : {ready[0], ready[1], done[0], done[1]}) ::close(fd);
  EXPECT_EQ(jam::dump::open_dump(path).particle_frame_count(), 1u);
}

// ------------------------------------------------------------------ speed

// A run-sized dump: 0.5 s of wall signals at 0.1 ms (5000 samples), 2000 contact frames of
// ~300 contacts, 50 particle frames of 2000 grains. Prints the times; the bounds are loose
// (a slow CI machine must pass) but catch a reader that reads row by row.
TEST_F(DumpTest, ReadsARunSizedDumpQuickly) {
  Options o;
  o.slots = 2000;
  o.particle_frames = 50;
  o.contact_frames = 2000;
  o.contacts_per_frame = 300;
  o.samples = 5000;
  const Truth t = jam::testdump::make_truth(o);
  const std::string path = file("big.h5");
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a) {
    return std::chrono::duration<double>(clock::now() - a).count();
  };
  auto t0 = clock::now();
  {
    jam::testdump::Writer w(path, t);
    w.write_all();
  }
  const double write_s = seconds(t0);

  t0 = clock::now();
  const auto d = jam::dump::open_dump(path);
  const double open_s = seconds(t0);
  t0 = clock::now();
  const auto ts = d.read_timeseries();
  const double ts_s = seconds(t0);
  ASSERT_EQ(ts.size(), 5000u);

  t0 = clock::now();
  std::size_t contacts = 0;
  for (std::size_t j = 0; j < d.contact_frame_count(); ++j)
    contacts += d.read_contact_frame(j).contacts.size();
  const double frames_s = seconds(t0);
  EXPECT_EQ(contacts, t.overlap.size());

  t0 = clock::now();
  std::size_t batched = 0;
  for (std::size_t j = 0; j < d.contact_frame_count(); j += 100) {
    for (const auto& f : d.read_contact_frames(j, 100)) batched += f.contacts.size();
  }
  const double batch_s = seconds(t0);
  EXPECT_EQ(batched, contacts);

  t0 = clock::now();
  for (std::size_t k = 0; k < d.particle_frame_count(); ++k) d.read_particle_frame(k);
  const double particles_s = seconds(t0);

  std::printf(
      "[ timing ] file %.1f MB written in %.2f s; open+check %.4f s; timeseries (5000 x 3 signals) "
      "%.4f s;\n"
      "[ timing ] %zu contact frames (%zu contacts) one by one %.3f s, in batches of 100 %.3f s;\n"
      "[ timing ] %zu particle frames of %zu grains %.3f s\n",
      static_cast<double>(fs::file_size(path)) / 1e6, write_s, open_s, ts_s,
      d.contact_frame_count(), contacts, frames_s, batch_s, d.particle_frame_count(), o.slots,
      particles_s);
  EXPECT_LT(open_s + ts_s, 2.0);
  EXPECT_LT(frames_s, 20.0);
}


// Inputs the fuzz targets found (tests/data/fuzz/fuzz_dump_bytes): each is refused with a
// jam::Error, or read, but never crashes or makes the reader (or libhdf5) allocate what
// the file cannot hold.
TEST(DumpReaderFuzzFindings, EveryFindingIsReadOrRefusedWithAnIoError) {
  const char* root = std::getenv("JAMSCOPE_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  const fs::path dir = fs::path(root) / "tests/data/fuzz/fuzz_dump_bytes";
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    try {
      (void)jam::fuzz::read_whole_dump(e.path().string());
    } catch (const jam::Error& err) {
      EXPECT_NE(std::string(err.what()).find(e.path().string()), std::string::npos) << err.what();
    }
  }
  EXPECT_GE(files, 1u);
}

// A chunk index whose record says 4 GB for a chunk of a 44 KB file: libhdf5 allocated the
// 4 GB before it read (the fuzzer's out-of-memory finding); the reader now refuses it first.
TEST(DumpReaderFuzzFindings, ChunkLargerThanTheFileIsRefusedBeforeTheRead) {
  const char* root = std::getenv("JAMSCOPE_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  const std::string path = (fs::path(root) / "tests/data/fuzz/fuzz_dump_bytes/oom-chunk-size.h5").string();
  try {
    (void)jam::fuzz::read_whole_dump(path);
    FAIL() << "read a dump with a 4 GB chunk";
  } catch (const jam::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/particles/grains/position/value: expected chunks inside the file"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("a damaged chunk index"), std::string::npos) << e.what();
  }
}

// A chunk index record whose filter mask says "filters skipped" for a deflated chunk:
// libhdf5 1.10 then copied a whole 64 KB chunk out of the 165 bytes it had read (a heap
// overflow under ASan, found by CorruptedBytesAreIoErrorsNotCrashes while string attributes
// were variable-length, which moved the damage). The reader now refuses the record first,
// both a mask naming filters the dataset lacks and a raw chunk of the wrong size.
TEST(DumpReaderFuzzFindings, SkippedFiltersOnACompressedChunkAreRefusedBeforeTheRead) {
  const char* root = std::getenv("JAMSCOPE_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  const fs::path finding = fs::path(root) / "tests/data/h5/skipped-filter-mask.h5";
  auto refusal = [](const std::string& path) {
    try {
      (void)jam::fuzz::read_whole_dump(path);
    } catch (const jam::IoError& e) {
      return std::string(e.what());
    }
    return std::string("read without an error");
  };
  const std::string a = refusal(finding.string());
  EXPECT_NE(a.find("/timeseries/base_force/step: expected chunks whose filter mask names the dataset's 2 filter(s), "
                   "got mask 171 (a damaged chunk index)"),
            std::string::npos)
      << a;
  // The same record with both filters marked skipped (mask 3, byte 19688 of the file).
  std::vector<char> bytes(fs::file_size(finding));
  std::ifstream(finding, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_EQ(static_cast<unsigned char>(bytes[19688]), 171u);
  bytes[19688] = 3;
  const std::string copy = (fs::temp_directory_path() / ("jamscope_mask3_" + std::to_string(::getpid()) + ".h5")).string();
  std::ofstream(copy, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::string b = refusal(copy);
  fs::remove(copy);
  EXPECT_NE(b.find("/timeseries/base_force/step: expected an unfiltered chunk of 65536 bytes, got 165 bytes"),
            std::string::npos)
      << b;
}

}  // namespace test_dump_reader
