// `jamscope import` (analysis/io_import): LIGGGHTS / LAMMPS text output -> dump schema v1.
//
// The test writes a small case twice from the same numbers: natively with
// synthetic_dump.hpp's Writer, and as the text files LIGGGHTS would write (dump custom of
// 12 particles in shuffled order, one inserted and one removed on the way; dump local of
// pair/gran/local and of two wall/gran/local computes, one with a mesh-id column; a fix
// print table of the wall forces with a short and a long planted jam). Then:
//  (a) the imported dump passes check_dump and open_dump and holds every value of the text
//      bit for bit;
//  (b) `analyse` gives the same summary.json for both (jamming, layer, correlation, case);
//  (c) each bad input stops with a message naming the file, the line and what was wanted,
//      and leaves no output behind;
// plus the fallbacks: zero angular velocity without omega columns, the blade position from
// the parameters without blade columns, contact geometry from the particle snapshot.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/io_import/import_dump.hpp"
#include "analysis/io_import/liggghts_text.hpp"
#include "analysis/pipeline/analysis_outputs.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/schema.hpp"
#include "sim/schema/schema_check.hpp"
#include "tests/support/synthetic_dump.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_import_liggghts {

namespace fs = std::filesystem;
namespace sc = jam::schema;
namespace io = jam::io_import;
using nlohmann::json;
using Vec3 = std::array<double, 3>;
using jam::testing::io_error_of;
using jam::testing::Rng;

constexpr double dt = 1e-5;                // [s]
constexpr double gap = 1.0e-4;             // [m] /parameters gap_height of the Writer
constexpr double speed = 5.0e-3;           // [m/s]
constexpr double motion_start = 0.002;     // [s]
constexpr double start_x = 1.0e-4;         // [m]
constexpr std::int64_t sample_every = 10;  // 0.1 ms
constexpr std::int64_t last_step = 12000;  // 0.12 s
constexpr double level = 20e-3, sigma = 0.4e-3;  // [N]
constexpr double f_weak = 1e-4, f_jam = 5e-3;    // [N]
const double nan = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::int64_t> k_ids = {2, 3, 5, 8, 13, 21, 34, 55, 89, 144, 233, 377};
constexpr std::size_t long_small = 2, long_large = 3, short_small = 4, short_large = 5;  // slots
constexpr std::size_t inserted = 10, removed = 11;  // slots of ids 233 (from frame 1) and 377 (until frame 1)
const std::vector<std::int64_t> k_particle_steps = {0, 5000, 8600, 12000};
const std::vector<std::int64_t> k_contact_steps = {0, 5000, 5050, 5100, 8300, 8600, 8900, 12000};

double blade_front(double t) { return start_x + speed * std::max(0.0, t - motion_start); }

struct Planted {
  double t0, t1, amplitude;
  bool long_jam;
};
const std::vector<Planted> k_planted = {{0.0500, 0.0515, 40 * sigma, false}, {0.0800, 0.0920, 40 * sigma, true}};

double jam_force(double t) {
  double f = 0.0;
  for (const Planted& p : k_planted) {
    if (t < p.t0 || t > p.t1) continue;
    const double u = t - p.t0, d = p.t1 - p.t0;
    if (!p.long_jam) {
      const double s = std::sin(std::numbers::pi * u / d);
      f += p.amplitude * s * s;
    } else {
      f += p.amplitude * std::max(0.0, std::min({1.0, u / 0.5e-3, (d - u) / 0.5e-3}));
    }
  }
  return f;
}

double gauss(Rng& r) {
  const double u = r.uniform(), v = r.uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

Vec3 unit(const Vec3& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// The case as the Writer's Truth; slots are the ids in ascending order (the importer's rule).
struct Case {
  jam::testdump::Truth truth;
  // Per contact frame, the rows of each file (indices into the truth's rows).
  std::vector<std::vector<std::size_t>> pair_rows, mesh_rows, side_rows;
  std::vector<std::vector<double>> table_position;  // per contact frame: the positions used
};

Case make_case() {
  Case cs;
  jam::testdump::Truth& t = cs.truth;
  jam::testdump::Options& o = t.options;
  const std::size_t n = k_ids.size();
  o.slots = n;
  t.dt = dt;
  t.config = "# native twin of the import test\n";
  t.edges = {4e-3, 1e-3, 1.5e-3};
  t.origin = {0.0, 0.0, 0.0};
  Rng rng(5);
  t.radius.assign(n, 0.0);
  t.species.assign(n, 1);
  std::vector<Vec3> home(n);
  for (std::size_t s = 0; s < n; ++s) {
    t.radius[s] = rng.uniform(15e-6, 35e-6);
    t.species[s] = s % 3 == 0 ? 2 : 1;
    home[s] = {rng.uniform(2e-4, 3e-3), rng.uniform(0.0, 1e-3), rng.uniform(t.radius[s], 6e-4)};
  }
  t.radius[long_large] = 40e-6;
  t.radius[long_small] = 20e-6;
  t.radius[short_large] = 40e-6;
  t.radius[short_small] = 40e-6 / 1.3;

  // The chains ride with the blade: the small particle under its bottom face, the large one
  // on the base ahead of it, touching.
  auto chain_at = [&](double time, std::size_t small, std::size_t large, double x_offset, double y) {
    const double x = blade_front(time), rs = t.radius[small], rl = t.radius[large];
    const double dz = (gap - rs) - rl, d = rs + rl;
    const double dx = std::sqrt(d * d - dz * dz);
    return std::pair<Vec3, Vec3>{{x - x_offset, y, gap - rs}, {x - x_offset + dx, y, rl}};
  };
  auto positions_at = [&](double time) {
    std::vector<Vec3> p = home;
    const auto lc = chain_at(time, long_small, long_large, 30e-6, 0.2e-3);
    const auto sh = chain_at(time, short_small, short_large, 100e-6, 0.6e-3);
    p[long_small] = lc.first;
    p[long_large] = lc.second;
    p[short_small] = sh.first;
    p[short_large] = sh.second;
    return p;
  };
  auto present = [&](std::size_t k, std::size_t s) {
    return !((s == inserted && k == 0) || (s == removed && k >= 2));
  };

  for (std::size_t k = 0; k < k_particle_steps.size(); ++k) {
    const std::int64_t step = k_particle_steps[k];
    const double time = static_cast<double>(step) * dt;
    t.particle_steps.push_back(step);
    t.particle_times.push_back(time);
    const auto p = positions_at(time);
    std::vector<std::int64_t> ids(n);
    std::vector<double> x(3 * n), v(3 * n), w(3 * n);
    for (std::size_t s = 0; s < n; ++s) {
      const bool on = present(k, s);
      ids[s] = on ? k_ids[s] : sc::empty_slot_id;
      for (std::size_t c = 0; c < 3; ++c) {
        x[3 * s + c] = on ? p[s][c] : nan;
        v[3 * s + c] = on ? rng.uniform(-1e-2, 1e-2) : nan;
        w[3 * s + c] = on ? rng.uniform(-20.0, 20.0) : nan;
      }
    }
    t.ids.push_back(ids);
    t.position.push_back(x);
    t.velocity.push_back(v);
    t.angular_velocity.push_back(w);
  }
  o.particle_frames = t.particle_steps.size();

  // Contact frames: rows in the importer's order (pair file, then the mesh wall file, then
  // the side wall file), geometry from the particle frame nearest in time.
  t.offsets.push_back(0);
  Rng crng(11);
  for (const std::int64_t step : k_contact_steps) {
    const double tc = static_cast<double>(step) * dt;
    t.contact_steps.push_back(step);
    t.contact_times.push_back(tc);
    std::size_t kf = 0;
    for (std::size_t k = 1; k < t.particle_times.size(); ++k)
      if (std::abs(t.particle_times[k] - tc) < std::abs(t.particle_times[kf] - tc)) kf = k;
    const auto p = positions_at(t.particle_times[kf]);
    cs.table_position.push_back(t.position[kf]);
    std::vector<std::size_t> pr, mr, sr;
    auto add = [&](std::vector<std::size_t>& list, std::int64_t a, std::int64_t b, const Vec3& fn, const Vec3& ft,
                   const Vec3& point, double overlap) {
      list.push_back(t.overlap.size());
      t.pair.insert(t.pair.end(), {a, b});
      t.normal_force.insert(t.normal_force.end(), fn.begin(), fn.end());
      t.tangential_force.insert(t.tangential_force.end(), ft.begin(), ft.end());
      t.point.insert(t.point.end(), point.begin(), point.end());
      t.overlap.push_back(overlap);
    };
    auto pp = [&](std::size_t a, std::size_t b, double f, double tangential) {
      const Vec3 nrm = unit({p[b][0] - p[a][0], p[b][1] - p[a][1], p[b][2] - p[a][2]});
      const double ra = t.radius[a];
      // Force on a: pushed away from b.
      add(pr, k_ids[a], k_ids[b], {-f * nrm[0], -f * nrm[1], -f * nrm[2]},
          {tangential * nrm[1], -tangential * nrm[0], 0.0},
          {p[a][0] + ra * nrm[0], p[a][1] + ra * nrm[1], p[a][2] + ra * nrm[2]}, 1e-8 * crng.uniform(-0.2, 1.0));
    };
    const std::vector<std::size_t> background = {0, 1, 6, 7, 8, 9, inserted, removed};
    std::vector<std::size_t> here;
    for (std::size_t s : background)
      if (present(kf, s)) here.push_back(s);
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t a = here[(i + static_cast<std::size_t>(step / 50)) % here.size()];
      const std::size_t b = here[(i + 3) % here.size()];
      if (a != b) pp(a, b, crng.exponential(f_weak), 0.1 * crng.exponential(f_weak));
    }
    pp(long_large, 0, 0.3 * f_weak, 0.0);
    const bool long_on = tc >= k_planted[1].t0 && tc <= k_planted[1].t1;
    const bool short_on = tc > k_planted[0].t0 && tc < k_planted[0].t1;
    auto chain = [&](std::size_t small, std::size_t large) {
      pp(large, small, f_jam, 0.0);
      add(mr, k_ids[small], sc::blade_wall_id, {0.0, 0.0, -f_jam}, {1e-5, 0.0, 0.0}, {p[small][0], p[small][1], gap},
          2e-9);
      add(mr, k_ids[large], sc::base_wall_id, {0.0, 0.0, f_jam}, {-1e-5, 0.0, 0.0}, {p[large][0], p[large][1], 0.0},
          3e-9);
    };
    if (long_on) chain(long_small, long_large);
    if (short_on) chain(short_small, short_large);
    for (std::size_t i = 0; i < 2; ++i) {  // weak wall contacts
      const std::size_t a = here[(i * 5 + static_cast<std::size_t>(step / 100)) % here.size()];
      add(mr, k_ids[a], i % 2 ? sc::base_wall_id : sc::blade_wall_id, {0.0, 0.0, 0.2 * f_weak}, {0.0, 1e-6, 0.0},
          {p[a][0], p[a][1], 0.0}, 1e-9);
    }
    if (step % 2 == 0) {
      const std::size_t a = here[static_cast<std::size_t>(step) % here.size()];
      add(sr, k_ids[a], -3, {0.0, 0.1 * f_weak, 0.0}, {0.0, 0.0, 1e-7}, {p[a][0], 0.0, p[a][2]}, 5e-10);
    }
    cs.pair_rows.push_back(pr);
    cs.mesh_rows.push_back(mr);
    cs.side_rows.push_back(sr);
    t.offsets.push_back(static_cast<std::int64_t>(t.overlap.size()));
  }
  o.contact_frames = t.contact_steps.size();

  Rng srng(3);
  for (std::int64_t step = 0; step <= last_step; step += sample_every) {
    const double ts = static_cast<double>(step) * dt;
    t.sample_steps.push_back(step);
    t.sample_times.push_back(ts);
    const double push = level + jam_force(ts) + sigma * gauss(srng);
    const double blade = 0.8 * level + jam_force(ts) + sigma * gauss(srng);
    t.base_force.insert(t.base_force.end(), {1e-4 * gauss(srng), 0.0, -push});
    t.blade_force.insert(t.blade_force.end(), {-blade, 0.0, 0.1 * blade});
    t.blade_position.insert(t.blade_position.end(), {blade_front(ts), 0.0, gap});
  }
  o.samples = t.sample_steps.size();
  return cs;
}

// ---------------------------------------------------------------- the text files

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string box_text(const jam::testdump::Truth& t, const char* flags) {
  std::string s = std::string("ITEM: BOX BOUNDS ") + flags + "\n";
  for (std::size_t c = 0; c < 3; ++c) s += g17(t.origin[c]) + " " + g17(t.origin[c] + t.edges[c]) + "\n";
  return s;
}

// LIGGGHTS' usual dump custom columns (with its doubled "type"), atoms in shuffled order.
std::string particles_text(const jam::testdump::Truth& t, bool omega = true) {
  std::string s;
  Rng shuffle(9);
  for (std::size_t k = 0; k < t.particle_steps.size(); ++k) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < t.radius.size(); ++i)
      if (t.ids[k][i] >= 0) order.push_back(i);
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[static_cast<std::size_t>(shuffle.uniform() * static_cast<double>(i))]);
    s += "ITEM: TIMESTEP\n" + std::to_string(t.particle_steps[k]) + "\nITEM: NUMBER OF ATOMS\n" +
         std::to_string(order.size()) + "\n" + box_text(t, "ff pp ff");
    s += std::string("ITEM: ATOMS id type type x y z ix iy iz vx vy vz fx fy fz ") +
         (omega ? "omegax omegay omegaz " : "") + "radius\n";
    for (std::size_t i : order) {
      const auto& x = t.position[k];
      const auto& v = t.velocity[k];
      const auto& w = t.angular_velocity[k];
      s += std::to_string(t.ids[k][i]) + " " + std::to_string(t.species[i]) + " " + std::to_string(t.species[i]);
      for (std::size_t c = 0; c < 3; ++c) s += " " + g17(x[3 * i + c]);
      s += " 0 0 0";
      for (std::size_t c = 0; c < 3; ++c) s += " " + g17(v[3 * i + c]);
      s += " 1e-07 -2e-07 3e-07";
      if (omega)
        for (std::size_t c = 0; c < 3; ++c) s += " " + g17(w[3 * i + c]);
      s += " " + g17(t.radius[i]) + "\n";
    }
  }
  return s;
}

std::size_t slot_of(std::int64_t id) {
  return static_cast<std::size_t>(std::find(k_ids.begin(), k_ids.end(), id) - k_ids.begin());
}

const char* k_pair_columns = "x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz fnx fny fnz ftx fty ftz delta cpx cpy cpz";
const char* k_wall_columns = "cpx cpy cpz x y z mesh tri id fx fy fz fnx fny fnz ftx fty ftz delta";

std::string entries_header(std::size_t columns) {
  std::string s = "ITEM: ENTRIES";
  for (std::size_t i = 1; i <= columns; ++i) s += " c_cl[" + std::to_string(i) + "]";
  return s + "\n";
}

// A dump local of pair/gran/local (pos id force force_normal force_tangential delta
// contactPoint) or of wall/gran/local (pos id force force_normal force_tangential delta).
std::string local_text(const Case& cs, const std::vector<std::vector<std::size_t>>& rows, bool wall) {
  const jam::testdump::Truth& t = cs.truth;
  std::string s;
  for (std::size_t j = 0; j < t.contact_steps.size(); ++j) {
    s += "ITEM: TIMESTEP\n" + std::to_string(t.contact_steps[j]) + "\nITEM: NUMBER OF ENTRIES\n" +
         std::to_string(rows[j].size()) + "\n" + box_text(t, "ff pp ff") + entries_header(wall ? 19 : 22);
    const auto& x = cs.table_position[j];
    for (std::size_t r : rows[j]) {
      const std::int64_t a = t.pair[2 * r], b = t.pair[2 * r + 1];
      auto v3 = [&](const std::vector<double>& v) {
        return g17(v[3 * r]) + " " + g17(v[3 * r + 1]) + " " + g17(v[3 * r + 2]);
      };
      auto pos = [&](std::int64_t id) {
        const std::size_t sl = slot_of(id);
        return g17(x[3 * sl]) + " " + g17(x[3 * sl + 1]) + " " + g17(x[3 * sl + 2]);
      };
      std::string total;
      for (std::size_t c = 0; c < 3; ++c)
        total += (c ? " " : "") + g17(t.normal_force[3 * r + c] + t.tangential_force[3 * r + c]);
      if (wall) {
        const int mesh = b == sc::base_wall_id ? 0 : 1;
        s += v3(t.point) + " " + pos(a) + " " + std::to_string(b == -3 ? 0 : mesh) + " 17 " + std::to_string(a) + " " +
             total + " " + v3(t.normal_force) + " " + v3(t.tangential_force) + " " + g17(t.overlap[r]) + "\n";
      } else {
        s += pos(a) + " " + pos(b) + " " + std::to_string(a) + " " + std::to_string(b) + " 0 " + total + " " +
             v3(t.normal_force) + " " + v3(t.tangential_force) + " " + g17(t.overlap[r]) + " " + v3(t.point) + "\n";
      }
    }
  }
  return s;
}

// fix print output, its title naming the columns.
std::string signals_text(const jam::testdump::Truth& t, bool blade_position = true) {
  std::string s = std::string("# step time base_fx base_fy base_fz blade_fx blade_fy blade_fz") +
                  (blade_position ? " blade_x blade_z" : "") + "\n";
  for (std::size_t i = 0; i < t.sample_steps.size(); ++i) {
    s += std::to_string(t.sample_steps[i]) + " " + g17(t.sample_times[i]);
    for (std::size_t c = 0; c < 3; ++c) s += " " + g17(t.base_force[3 * i + c]);
    for (std::size_t c = 0; c < 3; ++c) s += " " + g17(t.blade_force[3 * i + c]);
    if (blade_position) s += " " + g17(t.blade_position[3 * i]) + " " + g17(t.blade_position[3 * i + 2]);
    s += "\n";
  }
  return s;
}

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool any_note(const std::vector<std::string>& notes, const std::string& part) {
  return std::any_of(notes.begin(), notes.end(), [&](const std::string& n) { return contains(n, part); });
}

// The options the Writer's /parameters mirror.
io::ImportOptions case_options(const fs::path& dir) {
  io::ImportOptions o;
  o.particles = (dir / "particles.dump").string();
  o.pair_contacts = (dir / "pairs.dump").string();
  o.pair_columns = k_pair_columns;
  o.wall_contacts = {{"", (dir / "walls.dump").string()}, {"side", (dir / "side.dump").string()}};
  o.wall_columns = k_wall_columns;
  o.mesh_walls = io::parse_mesh_walls("0=base 1=blade", "--mesh-walls");
  o.signals = (dir / "signals.txt").string();
  o.time_step = dt;
  io::CaseParameters& p = o.parameters;
  const jam::testdump::Options def;
  p.gap_height = def.gap_height;
  p.blade_speed = 5.0e-3;
  p.blade_thickness = 2.0e-4;
  p.lift_start_time = 0.001;
  p.motion_start_time = 0.002;
  p.blade_start_x = 1.0e-4;
  p.base_type = "rough";
  p.base_top_z = 0.0;
  p.base_roughness_ra = 3.0e-6;
  p.layer_x_min = def.layer_x_min;
  p.layer_x_max = def.layer_x_max;
  p.d90 = 6.5e-5;
  p.surface_energy = 0.008;
  p.surface_energy_convention = "edem";
  p.seed = 42;
  o.command_line = "jamscope import particles.dump --time-step 1e-05 --out case.h5";
  o.author = "import test";
  o.output = (dir / "imported.h5").string();
  return o;
}

void write_case_files(const Case& cs, const fs::path& dir) {
  write_file(dir / "particles.dump", particles_text(cs.truth));
  write_file(dir / "pairs.dump", local_text(cs, cs.pair_rows, false));
  write_file(dir / "walls.dump", local_text(cs, cs.mesh_rows, true));
  write_file(dir / "side.dump", local_text(cs, cs.side_rows, true));
  write_file(dir / "signals.txt", signals_text(cs.truth));
}

// Bitwise equality, NaN equal to NaN.
void expect_same(const std::vector<double>& got, const std::vector<double>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (std::isnan(want[i])) {
      EXPECT_TRUE(std::isnan(got[i])) << what << "[" << i << "]";
    } else {
      EXPECT_EQ(got[i], want[i]) << what << "[" << i << "]";
    }
  }
}

std::vector<double> flat(const std::vector<std::vector<double>>& v) {
  std::vector<double> out;
  for (const auto& r : v) out.insert(out.end(), r.begin(), r.end());
  return out;
}

class ImportLiggghts : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new jam::testing::ScratchDir("import_suite");
    dir_ = &scratch_->path();
    case_ = new Case(make_case());
    write_case_files(*case_, *dir_);
    const auto t0 = std::chrono::steady_clock::now();
    report_ = new io::ImportReport(io::import_liggghts(case_options(*dir_)));
    import_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() {
    delete scratch_;
    delete case_;
    delete report_;
  }
  static jam::testing::ScratchDir* scratch_;
  static const fs::path* dir_;
  static Case* case_;
  static io::ImportReport* report_;
  static double import_seconds_;
};
jam::testing::ScratchDir* ImportLiggghts::scratch_ = nullptr;
const fs::path* ImportLiggghts::dir_ = nullptr;
Case* ImportLiggghts::case_ = nullptr;
io::ImportReport* ImportLiggghts::report_ = nullptr;
double ImportLiggghts::import_seconds_ = 0.0;

// ---------------------------------------------------------------- (a) round trip

TEST_F(ImportLiggghts, TheDumpPassesTheSchemaCheckAndHoldsEveryValue) {
  const jam::testdump::Truth& t = case_->truth;
  const std::string path = report_->output;
  EXPECT_LT(import_seconds_, 2.0);
  EXPECT_EQ(report_->slots, k_ids.size());
  EXPECT_EQ(report_->particle_frames, k_particle_steps.size());
  EXPECT_EQ(report_->contact_frames, k_contact_steps.size());
  EXPECT_EQ(report_->contact_rows, t.overlap.size());
  EXPECT_EQ(report_->samples, t.sample_steps.size());
  EXPECT_EQ(report_->slots_sometimes_empty, 2u);
  EXPECT_FALSE(fs::exists(path + ".import-tmp"));

  const sc::SchemaReport check = sc::check_dump(path);
  EXPECT_TRUE(check.ok()) << (check.messages().empty() ? "" : check.messages().front());
  EXPECT_TRUE(check.missing_parameters.empty());
  const jam::dump::Dump d = jam::dump::open_dump(path);
  EXPECT_TRUE(d.has().contacts && d.has().timeseries && d.has().parameters);
  ASSERT_EQ(d.particle_frame_count(), t.particle_steps.size());
  for (std::size_t k = 0; k < d.particle_frame_count(); ++k) d.read_particle_frame(k);
  for (std::size_t k = 0; k < d.contact_frame_count(); ++k) d.read_contact_frame(k);
  d.read_timeseries();

  const jam::h5::File f = jam::h5::File::open(path);
  auto v = [](const char* e) { return std::string(e) + "/value"; };
  EXPECT_EQ(f.read_ints(std::string(sc::position) + "/step"), t.particle_steps);
  expect_same(f.read_doubles(std::string(sc::position) + "/time"), t.particle_times, "particle time");
  expect_same(f.read_doubles(v(sc::position)), flat(t.position), "position");
  expect_same(f.read_doubles(v(sc::velocity)), flat(t.velocity), "velocity");
  expect_same(f.read_doubles(v(sc::angular_velocity)), flat(t.angular_velocity), "angular velocity");
  std::vector<std::int64_t> ids;
  for (const auto& r : t.ids) ids.insert(ids.end(), r.begin(), r.end());
  EXPECT_EQ(f.read_ints(v(sc::id)), ids);
  expect_same(f.read_doubles(sc::radius), t.radius, "radius");
  std::vector<std::int64_t> species(t.species.begin(), t.species.end());
  EXPECT_EQ(f.read_ints(sc::species), species);
  std::vector<double> edges;
  for (std::size_t k = 0; k < t.particle_steps.size(); ++k) edges.insert(edges.end(), t.edges.begin(), t.edges.end());
  expect_same(f.read_doubles(v(sc::box_edges)), edges, "box edges");
  expect_same(f.read_doubles(sc::box_origin), t.origin, "box origin");
  EXPECT_EQ(f.read_strings_attribute(sc::box, sc::boundary_attr), (std::vector<std::string>{"none", "periodic", "none"}));

  EXPECT_EQ(f.read_ints(sc::contacts_step), t.contact_steps);
  expect_same(f.read_doubles(sc::contacts_time), t.contact_times, "contact time");
  EXPECT_EQ(f.read_ints(sc::contacts_offset), t.offsets);
  EXPECT_EQ(f.read_ints(sc::contacts_pair), t.pair);
  expect_same(f.read_doubles(sc::contacts_normal_force), t.normal_force, "normal force");
  expect_same(f.read_doubles(sc::contacts_tangential_force), t.tangential_force, "tangential force");
  expect_same(f.read_doubles(sc::contacts_point), t.point, "point");
  expect_same(f.read_doubles(sc::contacts_overlap), t.overlap, "overlap");

  EXPECT_EQ(f.read_ints(sc::timeseries_step), t.sample_steps);
  expect_same(f.read_doubles(sc::timeseries_time), t.sample_times, "sample time");
  expect_same(f.read_doubles(v(sc::base_force)), t.base_force, "base force");
  expect_same(f.read_doubles(v(sc::blade_force)), t.blade_force, "blade force");
  expect_same(f.read_doubles(v(sc::blade_position)), t.blade_position, "blade position");

  // Units on every dataset the solver gives one.
  for (const std::string& ds : {v(sc::position), v(sc::velocity), v(sc::angular_velocity), v(sc::box_edges),
                                std::string(sc::radius), std::string(sc::box_origin), std::string(sc::contacts_time),
                                std::string(sc::contacts_normal_force), std::string(sc::contacts_tangential_force),
                                std::string(sc::contacts_point), std::string(sc::contacts_overlap),
                                std::string(sc::timeseries_time), v(sc::base_force), v(sc::blade_force),
                                v(sc::blade_position)})
    EXPECT_TRUE(f.has_attribute(ds, sc::unit_attr)) << ds;

  const char* p = sc::parameters;
  EXPECT_EQ(f.read_double_attribute(p, sc::param::time_step), dt);
  EXPECT_EQ(f.read_double_attribute(p, sc::param::gap_height), gap);
  EXPECT_EQ(f.read_double_attribute(p, sc::param::layer_x_max), 1.5e-3);
  EXPECT_EQ(f.read_string_attribute(p, sc::param::base_type), "rough");
  EXPECT_EQ(f.read_int_attribute(p, sc::param::seed), 42);
  const std::string config = f.read_string_attribute(p, sc::param::config);
  EXPECT_TRUE(contains(config, "jamscope import particles.dump --time-step 1e-05")) << config;
  for (const char* file : {"particles.dump", "pairs.dump", "walls.dump", "side.dump", "signals.txt"})
    EXPECT_TRUE(contains(config, (*dir_ / file).string())) << config;
  EXPECT_EQ(f.read_string_attribute(sc::parameters_walls, "-1"), "base");
  EXPECT_EQ(f.read_string_attribute(sc::parameters_walls, "-2"), "blade");
  EXPECT_EQ(f.read_string_attribute(sc::parameters_walls, "-3"), "side");
  EXPECT_EQ(f.read_string_attribute(sc::h5md_author, sc::name_attr), "import test");
  EXPECT_EQ(f.read_string_attribute(sc::h5md_creator, sc::name_attr), "jamscope");
  // The removed and the inserted particle are the notes about the source; nothing was computed.
  EXPECT_TRUE(any_note(report_->notes, "2 particle(s) absent from some snapshots")) << report_->notes.size();
  EXPECT_FALSE(any_note(report_->notes, "computed"));
  EXPECT_FALSE(any_note(report_->notes, "zero-filled"));
  EXPECT_TRUE(contains(f.read_string_attribute(p, "import_notes"), "absent from some snapshots"));
}

// ---------------------------------------------------------------- (b) same analysis

TEST_F(ImportLiggghts, AnalysisOfTheImportEqualsAnalysisOfTheNativeDump) {
  const fs::path native = *dir_ / "native.h5";
  jam::testdump::Writer(native.string(), case_->truth).write_all();
  jam::pipeline::OutputOptions opt;
  opt.plot = false;
  const auto a = jam::pipeline::analyse_to_directory(native.string(), *dir_ / "native-out", {}, opt);
  const auto b = jam::pipeline::analyse_to_directory(report_->output, *dir_ / "import-out", {}, opt);
  json sa = json::parse(read_text(*dir_ / "native-out" / "summary.json"));
  json sb = json::parse(read_text(*dir_ / "import-out" / "summary.json"));

  // The planted case is found: two jams, one of each class, with the chains under the blade.
  ASSERT_EQ(sa["jamming"]["short_count"], 1) << sa["jamming"].dump(1);
  ASSERT_EQ(sa["jamming"]["long_count"], 1);
  std::size_t clusters = 0;
  for (const json& e : sa["jamming"]["events"]) clusters += e["clusters"].is_array() ? e["clusters"].size() : 0;
  EXPECT_EQ(clusters, 2u) << sa["jamming"].dump(1);
  EXPECT_TRUE(sa["layer"]["x_min"].is_number());

  // The notes differ only in what is about the source.
  std::vector<std::string> na = sa["notes"], nb = sb["notes"];
  EXPECT_EQ(na, nb);
  for (json* s : {&sa, &sb}) {
    s->erase("input");
    s->erase("notes");
    (*s)["layer"].erase("seconds");  // wall-clock timings of the two analyses
  }
  EXPECT_EQ(sa["jamming"], sb["jamming"]);
  EXPECT_EQ(sa["layer"], sb["layer"]);
  EXPECT_EQ(sa["correlation"], sb["correlation"]);
  EXPECT_EQ(sa["case"], sb["case"]);
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(a.analysis.events.size(), b.analysis.events.size());
}

// ---------------------------------------------------------------- fallbacks

TEST(ImportFallbacks, WithoutOmegaColumnsTheAngularVelocityIsZeroAndSaysSo) {
  const jam::testing::ScratchDir scratch("import_no_omega");
  const fs::path& dir = scratch.path();
  const Case cs = make_case();
  write_file(dir / "p.dump", particles_text(cs.truth, false));
  io::ImportOptions o;
  o.particles = (dir / "p.dump").string();
  o.time_step = dt;
  o.output = (dir / "out.h5").string();
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_TRUE(any_note(r.notes, "no omegax omegay omegaz columns")) << r.notes.size();
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  EXPECT_FALSE(d.has().contacts);
  EXPECT_FALSE(d.has().timeseries);
  const jam::dump::ParticleFrame pf = d.read_particle_frame(1);
  for (const auto& w : pf.angular_velocity) EXPECT_EQ(w, (Vec3{0.0, 0.0, 0.0}));
  const jam::h5::File f = jam::h5::File::open(o.output);
  EXPECT_TRUE(contains(f.read_string_attribute(std::string(sc::angular_velocity) + "/value", "note"), "zero-filled"));
  EXPECT_TRUE(contains(f.read_string_attribute(sc::parameters, "import_notes"), "zero-filled"));
}

TEST(ImportFallbacks, WithoutBladeColumnsTheBladeIsPlacedFromTheParameters) {
  const jam::testing::ScratchDir scratch("import_no_blade");
  const fs::path& dir = scratch.path();
  const Case cs = make_case();
  write_file(dir / "p.dump", particles_text(cs.truth));
  write_file(dir / "s.txt", signals_text(cs.truth, false));
  io::ImportOptions o;
  o.particles = (dir / "p.dump").string();
  o.signals = (dir / "s.txt").string();
  o.time_step = dt;
  o.output = (dir / "out.h5").string();
  // Without the parameters it cannot: the schema needs a blade position.
  std::string msg = io_error_of([&] { io::import_liggghts(o); });
  EXPECT_TRUE(contains(msg, o.signals + ": line 1: the header")) << msg;
  EXPECT_TRUE(contains(msg, "lacks blade_x, blade_z")) << msg;
  EXPECT_TRUE(contains(msg, "--blade-start-x, --blade-speed, --motion-start-time, --base-top-z, --gap-height")) << msg;
  EXPECT_FALSE(fs::exists(o.output));

  o.parameters.blade_start_x = start_x;
  o.parameters.blade_speed = speed;
  o.parameters.motion_start_time = motion_start;
  o.parameters.base_top_z = 0.0;
  o.parameters.gap_height = gap;
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_TRUE(any_note(r.notes, "blade_position computed from the parameters")) << r.notes.size();
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  const jam::dump::Timeseries ts = d.read_timeseries();
  for (std::size_t i = 0; i < ts.size(); ++i) {
    EXPECT_EQ(ts.blade_position[i][0], blade_front(ts.time[i]));
    EXPECT_EQ(ts.blade_position[i][2], gap);
  }
}

// A pair file with only ids and the total force, a wall file with the contact point: the
// split, the overlap and the contact point come from the particle snapshot of the step.
TEST(ImportFallbacks, ContactGeometryFromTheSnapshotOfTheSameStep) {
  const jam::testing::ScratchDir scratch("import_geometry");
  const fs::path& dir = scratch.path();
  const std::string particles = R"(ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
0 0.0015
ITEM: ATOMS id type x y z vx vy vz radius
1 1 0.001 0.00099 0.0001 0 0 0 2e-05
2 1 0.001 0.00002 0.0001 0 0 0 2e-05
3 1 0.002 0.0005 2.5e-05 0 0 0 3e-05
)";
  // 1 and 2 touch across the periodic y seam: y1 = 0.99 mm, y2 = 0.02 mm + 1 mm.
  const std::string pairs = R"(ITEM: TIMESTEP
100
ITEM: NUMBER OF ENTRIES
1
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
0 0.0015
ITEM: ENTRIES c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6]
1 2 0 3e-4 -4e-4 1e-4
)";
  const std::string walls = R"(ITEM: TIMESTEP
100
ITEM: NUMBER OF ENTRIES
1
ITEM: BOX BOUNDS ff pp ff
0 0.004
0 0.001
0 0.0015
ITEM: ENTRIES c_wl[1] c_wl[2] c_wl[3] c_wl[4] c_wl[5] c_wl[6] c_wl[7]
0.002 0.0005 0 3 0 0 2e-3
)";
  write_file(dir / "p.dump", particles);
  write_file(dir / "pairs.dump", pairs);
  write_file(dir / "walls.dump", walls);
  io::ImportOptions o;
  o.particles = (dir / "p.dump").string();
  o.pair_contacts = (dir / "pairs.dump").string();
  o.pair_columns = "id1 id2 periodic fx fy fz";
  o.wall_contacts = {{"base", (dir / "walls.dump").string()}};
  o.wall_columns = "cpx cpy cpz id fx fy fz";
  o.time_step = 1e-6;
  o.output = (dir / "out.h5").string();
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_TRUE(any_note(r.notes, "split from fx fy fz along the line of centres")) << r.notes.size();
  EXPECT_TRUE(any_note(r.notes, "overlap computed as r1 + r2 - |x2 - x1|"));
  EXPECT_TRUE(any_note(r.notes, "contact points computed"));
  EXPECT_TRUE(any_note(r.notes, "the particle snapshot of the same step"));
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  ASSERT_EQ(d.contact_frame_count(), 1u);
  const jam::network::ContactFrame cf = d.read_contact_frame(0);
  ASSERT_EQ(cf.contacts.size(), 2u);
  auto near = [](const Vec3& a, const Vec3& b) {
    for (std::size_t c = 0; c < 3; ++c)
      if (std::abs(a[c] - b[c]) > 1e-15) return false;
    return true;
  };
  // The pair: normal (0, 1, 0) across the seam, 30 um apart, overlap 10 um.
  const jam::network::Contact& p = cf.contacts[0];
  EXPECT_EQ(p.id_a, 1);
  EXPECT_EQ(p.id_b, 2);
  EXPECT_TRUE(near(p.normal_force, {0.0, -4e-4, 0.0}));
  EXPECT_TRUE(near(p.tangential_force, {3e-4, 0.0, 1e-4}));
  EXPECT_NEAR(p.overlap, 1e-5, 1e-17);
  EXPECT_TRUE(near(p.point, {0.001, 0.000005, 1e-4})) << p.point[1];  // wrapped into the box
  // The wall contact: normal (0, 0, -1) to the base, overlap r - z = 5 um.
  const jam::network::Contact& w = cf.contacts[1];
  EXPECT_EQ(w.id_a, 3);
  EXPECT_EQ(w.id_b, sc::base_wall_id);
  EXPECT_TRUE(near(w.normal_force, {0.0, 0.0, 2e-3}));
  EXPECT_TRUE(near(w.tangential_force, {0.0, 0.0, 0.0}));
  EXPECT_NEAR(w.overlap, 5e-6, 1e-17);
  EXPECT_TRUE(near(w.point, {0.002, 0.0005, 0.0}));

  // The same pair file a step off the particle snapshot cannot be completed.
  std::string shifted = pairs;
  shifted.replace(shifted.find("100"), 3, "200");
  write_file(dir / "pairs.dump", shifted);
  o.overwrite = true;
  const std::string msg = io_error_of([&] { io::import_liggghts(o); });
  EXPECT_TRUE(contains(msg, o.pair_contacts + ": line 10: expected a particle snapshot at step 200")) << msg;
  EXPECT_TRUE(fs::exists(o.output));  // the earlier import is left as it was
  EXPECT_FALSE(fs::exists(o.output + ".import-tmp"));
}

// ---------------------------------------------------------------- (c) bad input

// Two snapshots of two particles; line 9 and 20 are the ATOMS headers.
std::string two_snapshots(const std::string& columns = "id type x y z vx vy vz radius",
                          const std::string& atom2 = "2 1 0.0015 0.0005 0.0001 0 0 0 2e-05",
                          const std::string& count = "2") {
  const std::string box = "ITEM: BOX BOUNDS ff pp ff\n0 0.004\n0 0.001\n0 0.0015\n";
  return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + count + "\n" + box + "ITEM: ATOMS " + columns +
         "\n1 1 0.001 0.0005 0.0001 0 0 0 2e-05\n" + atom2 +
         "\nITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n" + box + "ITEM: ATOMS " + columns +
         "\n1 1 0.001 0.0005 0.0001 0 0 0 2e-05\n2 1 0.0015 0.0005 0.0001 0 0 0 2e-05\n";
}

class ImportBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<jam::testing::ScratchDir>(std::string("import_") +
                                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    dir_ = scratch_->path();
    o_.particles = (dir_ / "p.dump").string();
    o_.time_step = 1e-6;
    o_.output = (dir_ / "out.h5").string();
  }
  void TearDown() override { scratch_.reset(); }
  // The message of a failing import, which must leave no output behind.
  std::string fails() {
    const std::string msg = io_error_of([&] { io::import_liggghts(o_); });
    EXPECT_FALSE(fs::exists(o_.output)) << msg;
    EXPECT_FALSE(fs::exists(o_.output + ".import-tmp")) << msg;
    return msg;
  }
  std::unique_ptr<jam::testing::ScratchDir> scratch_;
  fs::path dir_;
  io::ImportOptions o_;
};

TEST_F(ImportBadInput, MissingAtomColumnsAreListedByName) {
  write_file(o_.particles, two_snapshots("id type x y z vy vz"));
  EXPECT_EQ(fails(), o_.particles + ": line 9: ATOMS header lacks radius (or diameter), vx");
  write_file(o_.particles, two_snapshots("type xs ys vx vy vz omegax omegaz diameter"));
  EXPECT_EQ(fails(), o_.particles + ": line 9: ATOMS header lacks id, zs, omegay (with the other omega columns)");
}

TEST_F(ImportBadInput, FewerAtomLinesThanNumberOfAtoms) {
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "2 1 0.0015 0.0005 0.0001 0 0 0 2e-05",
                                         "3"));
  EXPECT_EQ(fails(), o_.particles +
                         ": line 12: expected 3 atom lines (NUMBER OF ATOMS at line 3), got 2 before ITEM: TIMESTEP");
  std::string text = two_snapshots();
  text.resize(text.rfind("2 1 0.0015"));
  write_file(o_.particles, text);
  EXPECT_EQ(fails(), o_.particles +
                         ": line 21: expected 2 atom lines (NUMBER OF ATOMS at line 14), got 1 before the end of the file "
                         "(the file ends there: a run that stopped early? --drop-incomplete-last imports the snapshots "
                         "before it)");
  // A run killed while writing its last snapshot: what is before it, on request.
  o_.drop_incomplete_last = true;
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.particle_frames, 1u);
  EXPECT_TRUE(any_note(r.notes, "the last snapshot, cut short by the end of the file at line 21, dropped"));
  fs::remove(o_.output);
  // A last row cut mid-line, and a header cut short, are such tails too.
  write_file(o_.particles, two_snapshots().substr(0, two_snapshots().size() - 12));
  EXPECT_EQ(io::import_liggghts(o_).particle_frames, 1u);
  fs::remove(o_.output);
  write_file(o_.particles, two_snapshots() + "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n");
  EXPECT_EQ(io::import_liggghts(o_).particle_frames, 2u);
  fs::remove(o_.output);
  // Bad data with more of the file after it is not a tail.
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "2 1 0.0015 0.0005 0.0001 abc 0 0 2e-05"));
  EXPECT_EQ(fails(), o_.particles + ": line 11: vx: expected a number, got 'abc'");
}

TEST_F(ImportBadInput, NonNumericValuesAndShortLines) {
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "2 1 0.0015 0.0005 0.0001 abc 0 0 2e-05"));
  EXPECT_EQ(fails(), o_.particles + ": line 11: vx: expected a number, got 'abc'");
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "2 1 0.0015 0.0005 0.0001 nan 0 0 2e-05"));
  EXPECT_EQ(fails(), o_.particles + ": line 11: vx: expected a finite number, got 'nan'");
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "2.5 1 0.0015 0.0005 0.0001 0 0 0 2e-05"));
  EXPECT_EQ(fails(), o_.particles + ": line 11: id: expected an integer, got '2.5'");
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "2 1 0.0015 0.0005 0.0001 0 0 2e-05"));
  EXPECT_EQ(fails(), o_.particles + ": line 11: expected 9 values (the ATOMS columns of line 9), got 8");
  write_file(o_.particles, "ITEM: TIMESTEP\nzero\n");
  EXPECT_EQ(fails(), o_.particles + ": line 2: ITEM: TIMESTEP: expected an integer, got 'zero'");
  write_file(o_.particles, "");
  EXPECT_EQ(fails(), o_.particles + ": expected at least one snapshot (ITEM: TIMESTEP), got none");
}

TEST_F(ImportBadInput, ARadiusThatChangesNamesTheLineAndTheId) {
  write_file(o_.particles, two_snapshots());
  std::string text = two_snapshots();
  text.replace(text.rfind("2e-05"), 5, "3e-05");
  write_file(o_.particles, text);
  EXPECT_EQ(fails(), o_.particles +
                         ": line 22: id 2: radius 3e-05 differs from 2e-05 at line 11 (the schema keeps one radius per "
                         "particle)");
}

TEST_F(ImportBadInput, StepsOutOfOrderAndTheSameIdTwice) {
  std::string text = two_snapshots();
  text.replace(text.find("\n100\n"), 5, "\n0\n");
  write_file(o_.particles, text);
  // A repeated step (LAMMPS writes one at the start of each run) is skipped with a note.
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.particle_frames, 1u);
  EXPECT_TRUE(any_note(r.notes, "1 snapshot(s) repeating the previous step"));
  fs::remove(o_.output);
  text = two_snapshots();
  text.replace(text.find("\n0\n"), 3, "\n500\n");
  write_file(o_.particles, text);
  EXPECT_EQ(fails(), o_.particles +
                         ": line 12: ITEM: TIMESTEP: expected a step above 500 (snapshots in time order), got 100");
  write_file(o_.particles, two_snapshots("id type x y z vx vy vz radius", "1 1 0.0015 0.0005 0.0001 0 0 0 2e-05"));
  EXPECT_EQ(fails(), o_.particles + ": line 11: id 1 twice in the snapshot at line 1 (also at line 10)");
}

TEST_F(ImportBadInput, AnExistingOutputNeedsOverwrite) {
  write_file(o_.particles, two_snapshots());
  write_file(o_.output, "an earlier dump");
  EXPECT_EQ(io_error_of([&] { io::import_liggghts(o_); }),
            o_.output + ": already exists (pass --overwrite to replace it)");
  EXPECT_EQ(read_text(o_.output), "an earlier dump");
  o_.overwrite = true;
  io::import_liggghts(o_);
  EXPECT_TRUE(sc::check_dump(o_.output).ok());
}

const std::string k_pairs_head =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS ff pp ff\n0 0.004\n0 0.001\n0 0.0015\n"
    "ITEM: ENTRIES c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9] c_pl[10] c_pl[11]\n";

TEST_F(ImportBadInput, PairColumnsThatLackWhatIsNeededOrDoNotFit) {
  write_file(o_.particles, two_snapshots());
  o_.pair_contacts = (dir_ / "pairs.dump").string();
  write_file(o_.pair_contacts, k_pairs_head + "1 2 0 1e-4 0 0 1e-5 0 0 1e-9 0\n");
  o_.pair_columns = "id1 - periodic fnx fny fnz ftx fty - delta -";
  EXPECT_EQ(fails(), o_.pair_contacts + ": line 9: the columns (--pair-columns) lack id2, ftz");
  o_.pair_columns = "id1 id2 fx fy fz";
  EXPECT_EQ(fails(), o_.pair_contacts + ": line 9: --pair-columns names 5 columns, the ENTRIES header has 11 (c_pl[1] "
                                        "c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9] c_pl[10] c_pl[11])");
  o_.pair_columns.clear();
  EXPECT_TRUE(contains(fails(), ": line 9: the columns (the ENTRIES header) lack id1, id2, fnx, fny, fnz (or fx, fy, fz)"));
  o_.pair_columns = "id1 id2 periodic fnx fny fnz ftx fty ftz delta delta";
  EXPECT_EQ(fails(), o_.pair_contacts + ": line 9: --pair-columns names delta twice");
}

TEST_F(ImportBadInput, AContactNamingAParticleAbsentFromTheSnapshot) {
  // Particle 3 exists only at step 200; the contacts are at step 100.
  write_file(o_.particles, two_snapshots() +
                               "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff pp ff\n0 0.004\n0 "
                               "0.001\n0 0.0015\nITEM: ATOMS id type x y z vx vy vz radius\n3 1 0.002 0.0005 0.0001 0 0 0 "
                               "2e-05\n");
  o_.pair_contacts = (dir_ / "pairs.dump").string();
  o_.pair_columns = "id1 id2 periodic fnx fny fnz ftx fty ftz delta -";
  write_file(o_.pair_contacts, k_pairs_head + "1 99 0 1e-4 0 0 1e-5 0 0 1e-9 0\n");
  EXPECT_EQ(fails(), o_.pair_contacts + ": line 10: id2 = 99: expected a particle of " + o_.particles +
                         ", got an id absent from every snapshot");
  write_file(o_.pair_contacts, k_pairs_head + "3 1 0 1e-4 0 0 1e-5 0 0 1e-9 0\n");
  EXPECT_EQ(fails(), o_.pair_contacts + ": line 10: id1 = 3: expected a particle of the snapshot at step 100 (" +
                         o_.particles + " line 12), got an id absent from it");
  write_file(o_.pair_contacts, k_pairs_head + "1 2 0 1e-4 0 0 1e-5 0 x 1e-9 0\n");
  EXPECT_EQ(fails(), o_.pair_contacts + ": line 10: ftz (column 9): expected a number, got 'x'");
  // Fine with the ids right: the contact point comes from the snapshot.
  write_file(o_.pair_contacts, k_pairs_head + "1 2 0 1e-4 0 0 1e-5 0 0 1e-9 0\n");
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.contact_rows, 1u);
  EXPECT_TRUE(sc::check_dump(o_.output).ok());
}

TEST_F(ImportBadInput, WallFilesNeedTheirWallAndTheContactPoint) {
  write_file(o_.particles, two_snapshots());
  o_.wall_contacts = {{"", (dir_ / "walls.dump").string()}};
  o_.mesh_walls = io::parse_mesh_walls("0=base 1=blade", "--mesh-walls");
  write_file(o_.wall_contacts[0].path, k_pairs_head + "0.001 0.0005 0 1 2 0 1e-4 0 0 1e-5 1e-9\n");
  o_.wall_columns = "cpx cpy cpz id mesh - fnx fny fnz ftx delta";
  EXPECT_EQ(fails(), o_.wall_contacts[0].path + ": line 9: the columns (--wall-columns) lack fty, ftz");
  o_.wall_columns = "- cpy cpz id mesh fx fnx fny fnz ftx delta";
  EXPECT_EQ(fails(), o_.wall_contacts[0].path + ": line 9: the columns (--wall-columns) lack fy, fz, fty, ftz, cpx");
  o_.wall_columns = "- - - id mesh fx fy fz - - delta";
  EXPECT_EQ(fails(), o_.wall_contacts[0].path +
                         ": line 9: the columns (--wall-columns) lack cpx, cpy, cpz (the contact point: the first "
                         "three values of wall/gran/local's pos)");
  o_.wall_columns = "cpx cpy cpz id mesh fx fy fz - - delta";
  EXPECT_EQ(fails(), o_.wall_contacts[0].path +
                         ": line 10: mesh = 2: expected a mesh id that --mesh-walls names, got one it does not");
  EXPECT_THROW(io::parse_mesh_walls("0=base 0=blade", "--mesh-walls"), jam::ConfigError);
  EXPECT_THROW(io::parse_mesh_walls("base", "--mesh-walls"), jam::ConfigError);
}

TEST_F(ImportBadInput, SignalTables) {
  write_file(o_.particles, two_snapshots());
  o_.signals = (dir_ / "s.txt").string();
  write_file(o_.signals, "# Fix print output for fix out\n0 1 2 3 4 5 6 7 8\n");
  EXPECT_EQ(fails(), o_.signals + ": line 1: the header (line 1; name the columns with --signal-columns) lacks step "
                                  "(or time), base_fx, base_fy, base_fz, blade_fx, blade_fy, blade_fz");
  o_.signal_columns = "step base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z";
  write_file(o_.signals, "# Fix print output for fix out\n0 1 2 3 4 5 6 7 8\n10 1 2 3 4 5 6 7\n");
  EXPECT_EQ(fails(), o_.signals + ": line 3: expected 9 numbers (the columns named by --signal-columns), got 8 values: "
                                  "'10 1 2 3 4 5 6 7'");
  write_file(o_.signals, "0 1 2 3 4 5 6 7 8\n10 1 2 3 4 5 6 7 oops\n");
  EXPECT_EQ(fails(), o_.signals + ": line 2: blade_z: expected a number, got 'oops'");
  write_file(o_.signals, "10 1 2 3 4 5 6 7 8\n0 1 2 3 4 5 6 7 8\n");
  EXPECT_EQ(fails(), o_.signals + ": line 2: expected a step above 10 (rows in time order), got 0");
  // Thermo-style: the header's names, a negated column, "Loop time" ends the table.
  o_.signal_columns.clear();
  write_file(o_.signals, "Step Time base_fx base_fy -base_fz blade_fx blade_fy blade_fz blade_x blade_z\n"
                         "0 0 1 2 3 4 5 6 7 8\n10 1e-05 1 2 3 4 5 6 7 8\n10 1e-05 1 2 3 4 5 6 7 8\n"
                         "Loop time of 1.5 on 1 procs\n");
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.samples, 2u);
  EXPECT_TRUE(any_note(r.notes, "column -base_fz negated into base_fz"));
  const jam::dump::Dump d = jam::dump::open_dump(o_.output);
  EXPECT_EQ(d.read_timeseries().base_force[1][2], -3.0);
  fs::remove(o_.output);
  write_file(o_.signals, "Step Time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z\n"
                         "0 0 1 2 3 4 5 6 7 8\n10 2e-05 1 2 3 4 5 6 7 8\n");
  EXPECT_EQ(fails(), o_.signals + ": line 3: time = 2e-05 s: expected step x --time-step = 10 x 1e-06 = 1e-05 s (is "
                                  "--time-step right?)");
}

// A whole LAMMPS log as --signals (LAMMPS 29 Sep 2021, Debian's 20220106 package): the
// processor grid and the other numeric lines around the thermo tables are not rows; a
// second run's table is appended (its first row repeats the step the first run ended on),
// WARNING lines between rows are skipped, and each of these is noted.
TEST_F(ImportBadInput, WholeLammpsLogsWithTwoRuns) {
  write_file(o_.particles, two_snapshots());
  o_.signals = (dir_ / "spread.log").string();
  const std::string head =
      "LAMMPS (29 Sep 2021 - Update 2)\n"
      "OMP_NUM_THREADS environment is not set. Defaulting to 1 thread. (src/comm.cpp:98)\n"
      "  using 1 OpenMP thread(s) per MPI task\n"
      "Reading data file ...\n"
      "  orthogonal box = (0.0000000 0.0000000 0.0000000) to (0.0040000 0.0010000 0.0015000)\n"
      "  1 by 1 by 1 MPI processor grid\n"
      "  reading atoms ...\n"
      "  2 atoms\n"
      "  read_data CPU = 0.001 seconds\n"
      "Setting up Verlet run ...\n"
      "  Unit style    : si\n"
      "  Current step  : 0\n"
      "  Time step     : 1e-06\n"
      "Per MPI rank memory allocation (min/avg/max) = 5.906 | 5.906 | 5.906 Mbytes\n";
  const std::string header = "Step Time v_bfx v_bfy v_bfz v_dfx v_dfy v_dfz v_bx v_bz \n";
  const std::string run1 = header +
                           "       0            0  1 2 3 4 5 6 7 8 \n"
                           "       5        5e-06  1 2 3 4 5 6 7 8 \n"
                           "Loop time of 0.0012 on 1 procs for 5 steps with 2 atoms\n\n"
                           "99.6% CPU use with 1 MPI tasks x 1 OpenMP threads\n\n"
                           "MPI task timing breakdown:\n"
                           "Pair    | 0.0001     | 0.0001     | 0.0001     |   0.0 | 12.03\n"
                           "Nlocal:        2.00000 ave           2 max           2 min\n"
                           "Histogram: 1 0 0 0 0 0 0 0 0 0\n"
                           "Setting up Verlet run ...\n"
                           "  Current step  : 5\n";
  const std::string run2 = header +
                           "       5        5e-06  1 2 3 4 5 6 7 8 \n"
                           "WARNING: Fix wall/gran/region contact with a moving region (src/fix.cpp:1)\n"
                           "      10        1e-05  1 2 3 4 5 6 7 9 \n";
  const std::string loop = "Loop time of 0.0011 on 1 procs for 5 steps with 2 atoms\n\nTotal wall time: 0:00:00\n";
  write_file(o_.signals, head + run1 + run2 + loop);
  o_.signal_columns = "step time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z";
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.samples, 3u);  // steps 0, 5, 10
  EXPECT_TRUE(any_note(r.notes, "2 thermo tables (one per run; headers at lines 15, 28) read in order"));
  EXPECT_TRUE(any_note(r.notes, "1 WARNING line(s) between the rows skipped"));
  EXPECT_TRUE(any_note(r.notes, "1 row(s) repeating the previous step"));
  const jam::dump::Dump d = jam::dump::open_dump(o_.output);
  EXPECT_EQ(d.read_timeseries().blade_position.back()[2], 9.0);
  fs::remove(o_.output);

  // A run killed mid-table: the rows so far, and a note that no "Loop time" ended it.
  write_file(o_.signals, head + run1 + run2);
  const io::ImportReport killed = io::import_liggghts(o_);
  EXPECT_EQ(killed.samples, 3u);
  EXPECT_TRUE(any_note(killed.notes, "the thermo table at line 28 has no 'Loop time' after it"));
  fs::remove(o_.output);

  // The header's own names, when they are the fields' names.
  o_.signal_columns.clear();
  write_file(o_.signals, head + "Step Time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z\n"
                                "0 0 1 2 3 4 5 6 7 8\n10 1e-05 1 2 3 4 5 6 7 8\n" + loop);
  EXPECT_EQ(io::import_liggghts(o_).samples, 2u);
  fs::remove(o_.output);

  // Names for a different number of columns than the thermo header has.
  o_.signal_columns = "step base_fx base_fy base_fz blade_fx blade_fy blade_fz";
  write_file(o_.signals, head + run1 + loop);
  EXPECT_EQ(fails(), o_.signals + ": line 15: --signal-columns names 7 columns, the thermo header has 10: '" +
                         header.substr(0, header.size() - 1) + "'");
}

// compute pair/local without `cutoff radius` writes every pair of the neighbour list: the
// pairs apart (negative overlap) with no force are dropped and counted; a stretched JKR
// neck (negative overlap, a force) stays a contact.
TEST(ImportFallbacks, PairLocalRowsOfPairsApartAreDropped) {
  const jam::testing::ScratchDir scratch("import_apart");
  const fs::path& dir = scratch.path();
  const std::string box = "ITEM: BOX BOUNDS ff pp ff\n0 0.004\n0 0.001\n0 0.0015\n";
  write_file(dir / "p.dump", "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n4\n" + box +
                                 "ITEM: ATOMS id type x y z vx vy vz radius\n"
                                 "1 1 0.001 0.0005 0.0001 0 0 0 2e-05\n"
                                 "2 1 0.001035 0.0005 0.0001 0 0 0 2e-05\n"
                                 "3 1 0.0011 0.0005 0.0001 0 0 0 2e-05\n"
                                 "4 1 0.001076 0.0005 0.0001 0 0 0 2e-05\n");
  write_file(dir / "pairs.dump", "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n3\n" + box +
                                     "ITEM: ENTRIES c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6]\n"
                                     "1 2 0 -1e-4 0 0\n1 3 0 0 0 0\n2 4 0 1e-6 0 0\n");
  io::ImportOptions o;
  o.particles = (dir / "p.dump").string();
  o.pair_contacts = (dir / "pairs.dump").string();
  o.pair_columns = "id1 id2 periodic fx fy fz";
  o.time_step = 1e-6;
  o.output = (dir / "out.h5").string();
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_TRUE(any_note(r.notes, "1 row(s) of pairs apart (negative overlap and no force")) << r.notes.size();
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  const jam::network::ContactFrame cf = d.read_contact_frame(0);
  ASSERT_EQ(cf.contacts.size(), 2u);
  EXPECT_EQ(cf.contacts[0].id_b, 2);
  EXPECT_NEAR(cf.contacts[0].overlap, 5e-6, 1e-12);
  EXPECT_EQ(cf.contacts[1].id_a, 2);
  EXPECT_EQ(cf.contacts[1].id_b, 4);
  EXPECT_NEAR(cf.contacts[1].overlap, -1e-6, 1e-12);
}

// LAMMPS 20220106 has no wall/gran/local: its wall contacts are the per-atom array of
// `fix wall/gran ... contacts` (flag, force on the atom, contact point, radius), written by
// dump custom (NUMBER OF ATOMS / ATOMS). The text below is what Debian's lmp wrote for a
// 40 um sphere 10 um into the base plane and one in the air.
TEST(ImportFallbacks, LammpsPerAtomWallContacts) {
  const jam::testing::ScratchDir scratch("import_wall_atoms");
  const fs::path& dir = scratch.path();
  const std::string box = "ITEM: BOX BOUNDS ff pp ff\n0.0000000000000000e+00 1.0000000000000000e-03\n"
                          "0.0000000000000000e+00 1.0000000000000000e-03\n0.0000000000000000e+00 1.0000000000000000e-03\n";
  write_file(dir / "p.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n" + box +
                                 "ITEM: ATOMS id type x y z vx vy vz radius\n"
                                 "1 1 0.0005 0.0005 3e-05 0 0 0 4e-05\n2 1 0.0002 0.0005 0.0005 0 0 0 4e-05\n");
  const std::string walls = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n" + box +
                            "ITEM: ATOMS id f_wz[1] f_wz[2] f_wz[3] f_wz[4] f_wz[5] f_wz[6] f_wz[7] f_wz[8]\n"
                            "1 1 0 0 0.00952381 0.0005 0.0005 0 4e-05\n2 0 0 0 0 0 0 0 0\n";
  write_file(dir / "walls.dump", walls);
  io::ImportOptions o;
  o.particles = (dir / "p.dump").string();
  o.wall_contacts = {{"base", (dir / "walls.dump").string()}};
  o.wall_columns = "id contact fx fy fz cpx cpy cpz -";
  o.time_step = 3e-7;
  o.output = (dir / "out.h5").string();
  const io::ImportReport r = io::import_liggghts(o);
  EXPECT_TRUE(any_note(r.notes, "a per-atom contacts array (dump custom of fix wall/gran ... contacts): 1 atom row(s)"));
  const jam::dump::Dump d = jam::dump::open_dump(o.output);
  const jam::network::ContactFrame cf = d.read_contact_frame(0);
  ASSERT_EQ(cf.contacts.size(), 1u);
  const jam::network::Contact& c = cf.contacts[0];
  EXPECT_EQ(c.id_a, 1);
  EXPECT_EQ(c.id_b, sc::base_wall_id);
  EXPECT_NEAR(c.normal_force[2], 0.00952381, 1e-15);
  for (const double ft : c.tangential_force) EXPECT_NEAR(ft, 0.0, 1e-15);
  EXPECT_NEAR(c.overlap, 1e-5, 1e-15);

  // Without the flag every atom would be a contact: the column is required.
  o.wall_columns = "id - fx fy fz cpx cpy cpz -";
  o.overwrite = true;
  EXPECT_EQ(io_error_of([&] { io::import_liggghts(o); }),
            o.wall_contacts[0].path +
                ": line 9: the columns (--wall-columns) lack contact (a per-atom file: the first value of fix "
                "wall/gran's contacts array, 1 in contact)");
  // Nor can a per-atom file hold pair contacts.
  o.wall_contacts.clear();
  o.pair_contacts = (dir / "walls.dump").string();
  o.pair_columns = "id1 - fx fy fz - - - -";
  EXPECT_TRUE(contains(io_error_of([&] { io::import_liggghts(o); }), "expected pair contacts as dump local entries"));
}

// `change_box all triclinic` makes LAMMPS write BOX BOUNDS xy xz yz and a tilt per line:
// with zero tilts the box is the orthogonal one; a tilted box is refused with its tilt.
TEST_F(ImportBadInput, TriclinicBoxesWithZeroTilt) {
  const std::string ortho = "ITEM: BOX BOUNDS ff pp ff\n0 0.004\n0 0.001\n0 0.0015\n";
  std::string text = two_snapshots();
  auto with_box = [&](const std::string& box) {
    std::string t = text;
    for (std::size_t at = t.find(ortho); at != std::string::npos; at = t.find(ortho, at + box.size()))
      t.replace(at, ortho.size(), box);
    return t;
  };
  write_file(o_.particles, with_box("ITEM: BOX BOUNDS xy xz yz ff pp ff\n0 0.004 0\n0 0.001 0.0\n0 0.0015 0\n"));
  EXPECT_EQ(io::import_liggghts(o_).particle_frames, 2u);
  fs::remove(o_.output);
  write_file(o_.particles, with_box("ITEM: BOX BOUNDS xy xz yz ff pp ff\n0 0.004 0\n0 0.001 1e-4\n0 0.0015 0\n"));
  EXPECT_EQ(fails(), o_.particles + ": line 7: xz = 1e-04: expected an orthogonal box (a triclinic one with zero "
                                    "tilt), got a tilted one: not supported");
  write_file(o_.particles, with_box("ITEM: BOX BOUNDS xy xz yz ff pp ff\n0 0.004\n0 0.001\n0 0.0015\n"));
  EXPECT_EQ(fails(), o_.particles + ": line 6: expected three numbers (xlo xhi xy), got '0 0.004'");
}

// Mesh ids named the wrong way round ("1=base 0=blade" for a file whose mesh 0 is the base)
// put the base above the blade: refused, naming both mean heights.
TEST_F(ImportBadInput, SwappedMeshWallsAreCaught) {
  write_file(o_.particles, two_snapshots());
  const std::string walls = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n2\nITEM: BOX BOUNDS ff pp ff\n0 0.004\n"
                            "0 0.001\n0 0.0015\nITEM: ENTRIES c_wl[1] c_wl[2] c_wl[3] c_wl[4] c_wl[5] c_wl[6] "
                            "c_wl[7] c_wl[8]\n"
                            "0.001 0.0005 8e-05 1 0 0 0 1e-4\n0.00148 0.0005 0.0001 2 1 1e-4 0 0\n";
  o_.wall_contacts = {{"", (dir_ / "walls.dump").string()}};
  write_file(o_.wall_contacts[0].path, walls);
  o_.wall_columns = "cpx cpy cpz id mesh fx fy fz";
  o_.mesh_walls = io::parse_mesh_walls("0=base 1=blade", "--mesh-walls");
  EXPECT_EQ(io::import_liggghts(o_).contact_rows, 2u);
  fs::remove(o_.output);
  o_.mesh_walls = io::parse_mesh_walls("1=base 0=blade", "--mesh-walls");
  std::string msg;
  try {
    io::import_liggghts(o_);
  } catch (const jam::ConfigError& e) {
    msg = e.what();
  }
  EXPECT_EQ(msg,
            "command line: --mesh-walls: the contacts named base lie above those named blade (mean contact-point z "
            "0.0001 m against 8e-05 m, 1 and 1 contacts): the two are the wrong way round? (\"1=base 0=blade\")");
  EXPECT_FALSE(fs::exists(o_.output));
}

// One file per snapshot (`dump ... dump*.txt`): the shell gives dump100 before dump50; the
// files are read in the order of their first step.
TEST_F(ImportBadInput, OneFilePerSnapshotInStepOrder) {
  const std::string both = two_snapshots();
  const std::size_t second = both.find("ITEM: TIMESTEP\n100");
  const std::string at0 = both.substr(0, second), at100 = both.substr(second);
  std::string at50 = at100;
  at50.replace(at50.find("\n100\n"), 5, "\n50\n");
  o_.particles = (dir_ / "dump100.txt").string();
  write_file(o_.particles, at100);
  write_file(dir_ / "dump50.txt", at50);
  write_file(dir_ / "dump0.txt", at0);
  o_.more_particles = {(dir_ / "dump50.txt").string(), (dir_ / "dump0.txt").string()};
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.particle_frames, 3u);
  EXPECT_TRUE(any_note(r.notes, "3 particle files read in the order of their first step: " +
                                    (dir_ / "dump0.txt").string() + " ... " + o_.particles));
  const jam::dump::Dump d = jam::dump::open_dump(o_.output);
  ASSERT_EQ(d.particle_times().size(), 3u);
  EXPECT_NEAR(d.particle_times()[1], 50e-6, 1e-18);
  fs::remove(o_.output);
  // A bad value in a later file names that file.
  std::string bad = at50;
  bad.replace(bad.find("2e-05\n"), 5, "abc");
  write_file(dir_ / "dump50.txt", bad);
  EXPECT_TRUE(contains(fails(), (dir_ / "dump50.txt").string() + ": line 10: radius: expected a number"));
}

// Rows after "Loop time" in a table that is not a log are not read silently.
TEST_F(ImportBadInput, RowsAfterLoopTimeAreNoted) {
  write_file(o_.particles, two_snapshots());
  o_.signals = (dir_ / "s.txt").string();
  write_file(o_.signals, "# step base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z\n"
                         "0 1 2 3 4 5 6 7 8\n5 1 2 3 4 5 6 7 8\nLoop time of 1.5 on 1 procs\n10 1 2 3 4 5 6 7 8\n");
  const io::ImportReport r = io::import_liggghts(o_);
  EXPECT_EQ(r.samples, 2u);
  EXPECT_TRUE(any_note(r.notes, "rows after 'Loop time' at line 4 ignored (from line 5)"));
}

TEST_F(ImportBadInput, OptionsAreChecked) {
  write_file(o_.particles, two_snapshots());
  o_.time_step = 0.0;
  EXPECT_THROW(io::import_liggghts(o_), jam::ConfigError);
  o_.time_step = 1e-6;
  o_.parameters.base_type = "bumpy";
  EXPECT_THROW(io::import_liggghts(o_), jam::ConfigError);
  o_.parameters.base_type.reset();
  o_.particles = (dir_ / "missing.dump").string();
  EXPECT_TRUE(contains(fails(), "missing.dump: cannot open"));
}

}  // namespace test_import_liggghts
