// The import side of `jamscope export lammps` (analysis/io_import): a rough base of frozen
// spheres (ImportOptions::base_particles) turns pair rows into base contacts with the
// forces on the particle and the geometry of the sphere; rows with exactly zero force (what
// LAMMPS 2021's pair/local writes for shallow JKR contacts) are dropped and counted; the
// folder of an exported deck is read through its manifest, and a run that did not finish is
// refused, naming the file, unless asked to import what is there.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/io_import/exported_deck.hpp"
#include "analysis/io_import/import_dump.hpp"
#include "sim/schema/schema.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_import_lammps_deck {

namespace fs = std::filesystem;
namespace io = jam::io_import;
namespace sc = jam::schema;
using Vec3 = std::array<double, 3>;
using jam::testing::io_error_of;

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

bool any_note(const std::vector<std::string>& notes, const std::string& part) {
  for (const auto& n : notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

bool near(const Vec3& a, const Vec3& b, double tol) {
  for (std::size_t c = 0; c < 3; ++c)
    if (std::abs(a[c] - b[c]) > tol) return false;
  return true;
}

// Particle 1 (r = 50 um) sits on cap 10 (R = 250 um) straight below it, 1 um into it;
// particle 2 touches cap 11 across the periodic y seam; a row of 1 and 2 (apart, still
// pulled: a JKR neck); a row of caps 10 and 11 (to skip); a zero-force row of 2 and cap 11.
const char* k_particles = R"(ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
-0.0005 0.0015
ITEM: ATOMS id type radius x y z vx vy vz
1 1 5e-05 0.001 0.0005 4.9e-05 0 0 0
2 1 5e-05 0.001 0.00098 0.0001 0 0 0
)";
const char* k_caps = R"(ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
-0.0005 0.0015
ITEM: ATOMS id type x y z vx vy vz radius
10 2 0.001 0.0005 -0.00025 0 0 0 0.00025
11 2 0.001 0.00027 0.0001 0 0 0 0.00025
)";
// Rows: id1 id2 fnx fny fnz ftx fty ftz (pair/local fx fy fz and p1-p3: forces on id1).
const char* k_pairs = R"(ITEM: TIMESTEP
100
ITEM: NUMBER OF ENTRIES
5
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
-0.0005 0.0015
ITEM: ENTRIES c_1[1] c_1[2] c_2[1] c_2[2] c_2[3] c_2[4] c_2[5] c_2[6]
10 1 0 0 -3e-05 1e-06 0 0
2 11 0 -2e-05 0 0 0 4e-06
1 2 0 -1e-06 0 0 0 0
10 11 0 0 0 0 0 0
2 11 0 0 0 0 0 0
)";

io::ImportOptions base_options(const fs::path& dir) {
  write_file(dir / "p.dump", k_particles);
  write_file(dir / "caps.dump", k_caps);
  write_file(dir / "pairs.dump", k_pairs);
  io::ImportOptions o;
  o.particles = (dir / "p.dump").string();
  o.pair_contacts = (dir / "pairs.dump").string();
  o.pair_columns = "id1 id2 fnx fny fnz ftx fty ftz";
  o.base_particles = (dir / "caps.dump").string();
  o.time_step = 1e-6;
  o.output = (dir / "out.h5").string();
  return o;
}

TEST(ImportBaseSpheres, PairRowsWithACapBecomeBaseContactsOnTheParticle) {
  const jam::testing::ScratchDir scratch("import_base_spheres");
  const io::ImportOptions o = base_options(scratch.path());
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_TRUE(any_note(r.notes, "2 row(s) with a sphere of the base")) << r.notes.size();
  EXPECT_TRUE(any_note(r.notes, "1 row(s) of two base spheres skipped"));
  EXPECT_TRUE(any_note(r.notes, "1 row(s) overlapping but with exactly zero force dropped"));
  EXPECT_EQ(r.slots, 2u);  // the caps are no particles of the dump
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  ASSERT_EQ(d.contact_frame_count(), 1u);
  const jam::network::ContactFrame cf = d.read_contact_frame(0);
  ASSERT_EQ(cf.contacts.size(), 3u);
  // Cap 10 first: the row's force is on the cap, the contact's on particle 1 (up, +z).
  const jam::network::Contact& a = cf.contacts[0];
  EXPECT_EQ(a.id_a, 1);
  EXPECT_EQ(a.id_b, sc::base_wall_id);
  EXPECT_TRUE(near(a.normal_force, {0, 0, 3e-5}, 1e-18));
  EXPECT_TRUE(near(a.tangential_force, {-1e-6, 0, 0}, 1e-18));
  // Centres 299 um apart, radii 50 + 250 um: 1 um of overlap; the point 49.5 um below 1.
  EXPECT_NEAR(a.overlap, 1e-6, 1e-15);
  EXPECT_TRUE(near(a.point, {0.001, 0.0005, 4.9e-05 - 4.95e-05}, 1e-15)) << a.point[2];
  // Particle 2 first: forces as written. Cap 11 (y = 0.27 mm) is 0.29 mm away across the
  // periodic y seam from particle 2 (y = 0.98 mm): 10 um of overlap, and the contact point
  // 45 um beyond 2's centre wraps into the box.
  const jam::network::Contact& b = cf.contacts[1];
  EXPECT_EQ(b.id_a, 2);
  EXPECT_EQ(b.id_b, sc::base_wall_id);
  EXPECT_TRUE(near(b.normal_force, {0, -2e-5, 0}, 1e-18));
  EXPECT_TRUE(near(b.tangential_force, {0, 0, 4e-6}, 1e-18));
  EXPECT_NEAR(b.overlap, 1e-5, 1e-15);
  EXPECT_TRUE(near(b.point, {0.001, 0.00098 + 4.5e-5 - 0.001, 0.0001}, 1e-15)) << b.point[1];
  const jam::network::Contact& c = cf.contacts[2];
  EXPECT_EQ(c.id_a, 1);
  EXPECT_EQ(c.id_b, 2);
}

TEST(ImportBaseSpheres, AnIdOfBothAParticleAndABaseSphereIsAnError) {
  const jam::testing::ScratchDir scratch("import_base_spheres_clash");
  io::ImportOptions o = base_options(scratch.path());
  std::string caps = k_caps;
  caps.replace(caps.find("\n10 2"), 5, "\n2 2 ");
  write_file(scratch.path() / "caps.dump", caps);
  const std::string msg = io_error_of([&] { io::import_liggghts(o); });
  EXPECT_NE(msg.find("caps.dump: line 10: id 2: expected a sphere of the base, got the id of a particle"),
            std::string::npos)
      << msg;
  EXPECT_FALSE(fs::exists(o.output));
}

// A deck folder as export writes it and LAMMPS fills it: the manifest gives every option.
void write_deck(const fs::path& dir, bool complete) {
  fs::create_directories(dir);
  write_file(dir / "particles.dump", k_particles);
  write_file(dir / "base_caps.dump", k_caps);
  write_file(dir / "pairs.dump", k_pairs);
  write_file(dir / "blade_contacts.dump", R"(ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
1
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
-0.0005 0.0015
ITEM: ATOMS id x y z f_blade[1] f_blade[2] f_blade[3] f_blade[4] f_blade[5] f_blade[6] f_blade[7]
2 0.001 0.00098 0.0001 1 -1e-05 0 0 0.00106 0.00098 0.0001
)");
  write_file(dir / "signals.txt",
             "step time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z\n"
             "0 0 0 0 0 0 0 0 0.0011 0\n100 0.0001 0 0 -3e-05 1e-05 0 0 0.0011 0.0001\n");
  if (complete) write_file(dir / "run-complete.txt", "jamscope-export: run complete at step 100\n");
  const nlohmann::json m = {
      {"format", io::kExportFormat},
      {"version", io::kExportFormatVersion},
      {"time_step", 1e-6},
      {"files",
       {{"input", "in.jamscope"},
        {"particles", "particles.dump"},
        {"pairs", "pairs.dump"},
        {"base_caps", "base_caps.dump"},
        {"blade_contacts", "blade_contacts.dump"},
        {"signals", "signals.txt"},
        {"complete", "run-complete.txt"}}},
      {"pair_columns", "id1 id2 fnx fny fnz ftx fty ftz"},
      {"wall_columns", "id x y z contact fx fy fz cpx cpy cpz"},
      {"signal_columns", "step time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z"},
      {"parameters",
       {{"gap_height", 1e-4},
        {"blade_speed", 0.08},
        {"blade_thickness", 1e-3},
        {"motion_start_time", 0.0},
        {"blade_start_x", 0.0011},
        {"base_type", "rough"},
        {"base_top_z", 0.0},
        {"surface_energy", 8e-3},
        {"surface_energy_convention", "edem"},
        {"seed", 7}}}};
  write_file(dir / io::kExportManifest, m.dump(1));
}

TEST(ImportExportedDeck, TheManifestGivesFilesColumnsAndParameters) {
  const jam::testing::ScratchDir scratch("import_exported_deck");
  const fs::path deck = scratch.path() / "deck";
  write_deck(deck, true);
  ASSERT_TRUE(io::is_exported_deck(deck.string()));
  EXPECT_FALSE(io::is_exported_deck(scratch.path().string()));
  io::ImportOptions o = io::exported_deck_options(deck.string(), false);
  EXPECT_FALSE(o.drop_incomplete_last);
  EXPECT_EQ(o.time_step, 1e-6);
  EXPECT_EQ(o.base_particles, (deck / "base_caps.dump").string());
  ASSERT_EQ(o.wall_contacts.size(), 1u);
  EXPECT_EQ(o.wall_contacts[0].name, "blade");
  EXPECT_EQ(*o.parameters.base_type, "rough");
  EXPECT_EQ(*o.parameters.seed, 7);
  EXPECT_EQ(*o.parameters.blade_start_x, 0.0011);
  o.output = (scratch.path() / "run.h5").string();
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_EQ(r.samples, 2u);
  EXPECT_EQ(r.contact_rows, 4u);  // 3 pair-file contacts + 1 blade contact
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  const jam::network::ContactFrame cf = d.read_contact_frame(0);
  bool blade = false;
  for (const auto& c : cf.contacts) blade = blade || (c.id_b == sc::blade_wall_id && c.id_a == 2);
  EXPECT_TRUE(blade);
}

TEST(ImportExportedDeck, ARunThatDidNotFinishIsRefusedUnlessAsked) {
  const jam::testing::ScratchDir scratch("import_exported_deck_cut");
  const fs::path deck = scratch.path() / "deck";
  write_deck(deck, false);
  std::string msg = io_error_of([&] { io::exported_deck_options(deck.string(), false); });
  EXPECT_NE(msg.find("run-complete.txt: missing: the LAMMPS run did not finish"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--drop-incomplete-last"), std::string::npos) << msg;
  EXPECT_TRUE(io::exported_deck_options(deck.string(), true).drop_incomplete_last);
  fs::remove(deck / "pairs.dump");
  msg = io_error_of([&] { io::exported_deck_options(deck.string(), true); });
  EXPECT_NE(msg.find("pairs.dump: missing: the LAMMPS run did not write it"), std::string::npos) << msg;
  write_file(deck / io::kExportManifest, R"({"format": "something else", "version": 1})");
  msg = io_error_of([&] { io::exported_deck_options(deck.string(), true); });
  EXPECT_NE(msg.find("jamscope-export.json: key 'format': expected \"jamscope-lammps-export\""), std::string::npos)
      << msg;
}

}  // namespace test_import_lammps_deck
