// The layer analysis of `jamscope analyse` on synthetic dumps with known
// answers: a lattice of spheres on the base plus one sphere cut by the
// region's x_max, one across the periodic y edge and one above the cut
// height (left out), so coverage (image and exact), phi, the PSD of layer
// and heap, counts and the files follow from formulas. Also the valid
// "nothing on the layer" result and the bad inputs: a region outside the
// domain (from the dump: a note; asked for: an error), no particle frames.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/layer/layer_analysis.hpp"
#include "tests/support/synthetic_dump.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_layer_analysis {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double pi = std::numbers::pi;

// Region [0.5, 1.5] mm x 1 mm (the box: x from -0.1 mm, 2 mm long, y periodic, 1 mm).
constexpr double x0 = 0.5e-3, x1 = 1.5e-3, W = 1.0e-3, gap = 1.0e-4;
constexpr double a = 100e-6, r_lat = 40e-6;  // lattice spacing and radius
constexpr int cols = 9, rows = 10;
constexpr double r_edge = 45e-6, r_wrap = 40e-6, r_high = 100e-6;

struct Layer {
  std::vector<double> x, y, z, r;
};

Layer planted() {
  Layer l;
  for (int i = 0; i < cols; ++i)
    for (int j = 0; j < rows; ++j) {
      l.x.push_back(x0 + (i + 0.5) * a);
      l.y.push_back((j + 0.5) * a);
      l.z.push_back(r_lat);
      l.r.push_back(r_lat);
    }
  auto add = [&](double x, double y, double z, double r) {
    l.x.push_back(x);
    l.y.push_back(y);
    l.z.push_back(z);
    l.r.push_back(r);
  };
  add(x1, 0.5e-3, r_edge, r_edge);       // half inside the region
  add(1.45e-3, 0.99e-3, r_wrap, r_wrap);  // across y = W
  add(1.0e-3, 0.5e-3, 0.6e-3, r_high);   // above base + gap: still heap
  return l;
}

// Frame 0: the heap (same particles, piled up away from the region); frame 1: `final_layer`.
jam::testdump::Truth make(const Layer& final_layer, jam::testdump::Options o = {}) {
  jam::testdump::Truth t;
  const std::size_t n = final_layer.r.size();
  o.slots = n;
  o.particle_frames = 2;
  o.contacts = false;
  o.timeseries = false;
  o.gap_height = gap;
  t.options = o;
  t.radius = final_layer.r;
  t.species.assign(n, 0);
  for (std::size_t k = 0; k < 2; ++k) {
    t.particle_steps.push_back(static_cast<std::int64_t>(1000 * k));
    t.particle_times.push_back(static_cast<double>(1000 * k) * t.dt);
    std::vector<std::int64_t> ids(n);
    std::vector<double> p(3 * n);
    for (std::size_t s = 0; s < n; ++s) {
      ids[s] = static_cast<std::int64_t>(10 + s);
      const bool heap = k == 0;
      p[3 * s] = heap ? 1.8e-3 : final_layer.x[s];
      p[3 * s + 1] = heap ? 0.5e-3 : final_layer.y[s];
      p[3 * s + 2] = heap ? 0.2e-3 + 1e-5 * static_cast<double>(s) : final_layer.z[s];
    }
    t.ids.push_back(ids);
    t.position.push_back(p);
    t.velocity.emplace_back(3 * n, 0.0);
    t.angular_velocity.emplace_back(3 * n, 0.0);
  }
  t.config = "# synthetic layer\n";
  return t;
}

std::string write(const jam::testdump::Truth& t, const fs::path& dir) {
  const std::string path = (dir / "layer.h5").string();
  jam::testdump::Writer w(path, t);
  w.write_all();
  return path;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool any_note(const std::vector<std::string>& notes, const std::string& part) {
  for (const auto& n : notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

double sphere(double r) { return 4.0 / 3.0 * pi * r * r * r; }

TEST(LayerAnalysis, PlantedLayerHasItsFormulaValues) {
  const jam::testing::ScratchDir scratch_planted("layer_planted");
  const fs::path& dir = scratch_planted.path();
  const std::string path = write(make(planted()), dir);
  const jam::dump::Dump d = jam::dump::open_dump(path);
  std::vector<std::string> notes;
  const auto la = jam::layer::analyse_layer(d, {}, notes);
  ASSERT_TRUE(la.has_value());
  const auto& l = *la;
  EXPECT_EQ(l.region.x_min, x0);
  EXPECT_EQ(l.region.x_max, x1);
  EXPECT_DOUBLE_EQ(l.region.width, W);
  EXPECT_TRUE(l.region.periodic_y);
  EXPECT_EQ(l.frame, 1u);
  EXPECT_NEAR(*l.cut_z, gap, 1e-15);
  EXPECT_EQ(l.particle_count, static_cast<std::size_t>(cols * rows + 2));
  EXPECT_EQ(l.above_cut, 1u);

  const double covered = cols * rows * pi * r_lat * r_lat + 0.5 * pi * r_edge * r_edge + pi * r_wrap * r_wrap;
  const double empty = 1.0 - covered / (W * (x1 - x0));
  EXPECT_NEAR(l.exact.empty_fraction, empty, 1e-10);
  EXPECT_NEAR(l.patches.empty_fraction, empty, 2e-3);  // the stated bound at the default pixel
  EXPECT_NEAR(l.pixel_size, 80e-6 / 25.0, 1e-12);     // D10 / 25
  // The empty space between separated discs is one connected patch.
  EXPECT_EQ(l.patches.patches.size(), 1u);

  const double volume = cols * rows * sphere(r_lat) + 0.5 * sphere(r_edge) + sphere(r_wrap);
  EXPECT_NEAR(l.phi, volume / (W * (x1 - x0)), 1e-12 * l.phi);

  EXPECT_DOUBLE_EQ(*l.d10, 80e-6);
  EXPECT_DOUBLE_EQ(*l.d50, 80e-6);
  EXPECT_DOUBLE_EQ(*l.d90, 80e-6);
  EXPECT_DOUBLE_EQ(*l.d_max, 90e-6);
  EXPECT_DOUBLE_EQ(*l.heap_d90, 80e-6);
  EXPECT_DOUBLE_EQ(*l.heap_d_max, 200e-6);
  EXPECT_EQ(l.heap_particles, static_cast<std::size_t>(cols * rows + 3));
  // Classes 80, 90, 200 um: the 200 um one never reached the layer.
  ASSERT_EQ(l.class_counts.size(), 3u);
  EXPECT_EQ(l.class_counts[0].layer, static_cast<std::size_t>(cols * rows + 1));
  EXPECT_EQ(l.class_counts[1].layer, 1u);
  EXPECT_EQ(l.class_counts[2].heap, 1u);
  EXPECT_EQ(l.class_counts[2].layer, 0u);
  EXPECT_DOUBLE_EQ(*l.largest_class_in_layer, 90e-6);

  // The profile: bins of the heap D90 (80 um, rounded to whole bins), its
  // volume adding up to phi; the empty strip past the lattice is emptier.
  double sum = 0.0;
  for (double v : l.profile_phi) sum += v * l.profile_bin;
  EXPECT_NEAR(sum / (x1 - x0), l.phi, 1e-9 * l.phi);
  EXPECT_GT(l.profile_empty.back(), l.profile_empty.front());
}

TEST(LayerAnalysis, AnalyseWritesTheLayerFilesAndKeys) {
  const jam::testing::ScratchDir scratch_files("layer_files");
  const fs::path& dir = scratch_files.path();
  const std::string path = write(make(planted()), dir);
  const auto run = jam::pipeline::analyse_to_directory(path, dir / "out", jam::pipeline::AnalysisParams{});
  for (const char* f : {"summary.json", "patches.csv", "layer_profile.csv", "size_classes.csv", "layer.png",
                        "patches.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "out" / "layer_strip.png"));  // no signal in this dump
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  const json& l = s["layer"];
  EXPECT_EQ(l["particle_count"], cols * rows + 2);
  EXPECT_EQ(l["patch_count"], 1);
  EXPECT_NEAR(l["empty_area_fraction_exact"].get<double>(), run.layer.layer->exact.empty_fraction, 1e-15);
  EXPECT_DOUBLE_EQ(l["d_max"].get<double>(), 90e-6);
  EXPECT_TRUE(s["correlation"]["p_value"].is_null());
  // patches.csv: a header and one row; layer_profile.csv: one row per bin.
  const std::string patches = read_text(dir / "out" / "patches.csv");
  EXPECT_EQ(std::count(patches.begin(), patches.end(), '\n'), 2);
  const std::string profile = read_text(dir / "out" / "layer_profile.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(profile.begin(), profile.end(), '\n')),
            run.layer.layer->profile_x.size() + 1);
}

TEST(LayerAnalysis, NothingOnTheLayerIsAllEmpty) {
  Layer l = planted();
  for (double& z : l.z) z += 1e-3;  // everything above the cut
  const jam::testing::ScratchDir scratch_empty("layer_empty");
  const fs::path& dir = scratch_empty.path();
  const std::string path = write(make(l), dir);
  const jam::dump::Dump d = jam::dump::open_dump(path);
  std::vector<std::string> notes;
  const auto la = jam::layer::analyse_layer(d, {}, notes);
  ASSERT_TRUE(la.has_value());
  EXPECT_EQ(la->particle_count, 0u);
  EXPECT_EQ(la->patches.empty_fraction, 1.0);
  EXPECT_EQ(la->exact.empty_fraction, 1.0);
  EXPECT_EQ(la->patches.patches.size(), 1u);
  EXPECT_EQ(la->phi, 0.0);
  EXPECT_FALSE(la->d10.has_value());
  EXPECT_TRUE(any_note(notes, "100 % empty"));
  // The whole command still writes its files, with nulls for the sizes.
  const auto run = jam::pipeline::analyse_to_directory(path, dir / "out", jam::pipeline::AnalysisParams{});
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(s["layer"]["empty_area_fraction"], 1.0);
  EXPECT_TRUE(s["layer"]["d50"].is_null());
}

TEST(LayerAnalysis, HeightCutAndRegionCanBeAsked) {
  const jam::testing::ScratchDir scratch_asked("layer_asked");
  const fs::path& dir = scratch_asked.path();
  const std::string path = write(make(planted()), dir);
  const jam::dump::Dump d = jam::dump::open_dump(path);
  std::vector<std::string> notes;
  jam::layer::LayerParams p;
  p.height_cut = 1e-3;  // now the high sphere counts too
  EXPECT_EQ(jam::layer::analyse_layer(d, p, notes)->particle_count, static_cast<std::size_t>(cols * rows + 3));
  p = {};
  p.x_min = 0.5e-3;
  p.x_max = 1.0e-3;  // the first 5 lattice columns
  const auto half = jam::layer::analyse_layer(d, p, notes);
  EXPECT_EQ(half->particle_count, static_cast<std::size_t>(5 * rows));
  EXPECT_EQ(half->region_source, "command line");
  EXPECT_NEAR(half->exact.empty_fraction, 1.0 - 5 * rows * pi * r_lat * r_lat / (W * 0.5e-3), 1e-10);
}

TEST(LayerAnalysis, BadRegionsAndMissingFrames) {
  const jam::testing::ScratchDir scratch_bad("layer_bad");
  const fs::path& dir = scratch_bad.path();
  // From the dump: a region past the box is a note and a null layer.
  jam::testdump::Options o;
  o.layer_x_max = 5e-3;
  {
    const std::string path = write(make(planted(), o), dir);
    const jam::dump::Dump d = jam::dump::open_dump(path);
    std::vector<std::string> notes;
    EXPECT_FALSE(jam::layer::analyse_layer(d, {}, notes).has_value());
    EXPECT_TRUE(any_note(notes, "outside the domain"));
    // Asked for on the command line: an error naming the dump.
    jam::layer::LayerParams p;
    p.x_min = -5e-3;
    p.x_max = 1e-3;
    const std::string msg = jam::testing::io_error_of([&] { jam::layer::analyse_layer(d, p, notes); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("outside the domain"), std::string::npos) << msg;
    p.frame = 7;
    p.x_min = p.x_max = std::nullopt;
    EXPECT_NE(jam::testing::io_error_of([&] { jam::layer::analyse_layer(d, p, notes); }).find("layer.frame 7"),
              std::string::npos);
  }
  // No particle frame at all: a note, no crash.
  {
    jam::testdump::Truth t = make(planted());
    t.options.particle_frames = 0;
    t.particle_steps.clear();
    t.particle_times.clear();
    const jam::testing::ScratchDir scratch_noframes("layer_noframes");
    const fs::path& d2 = scratch_noframes.path();
    const std::string path = write(t, d2);
    const jam::dump::Dump d = jam::dump::open_dump(path);
    std::vector<std::string> notes;
    EXPECT_FALSE(jam::layer::analyse_layer(d, {}, notes).has_value());
    EXPECT_TRUE(any_note(notes, "no particle frame"));
  }
}

}  // namespace test_layer_analysis
