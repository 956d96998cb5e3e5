// The interactive report figures' inputs, built without a browser (the browser test,
// tests/browser, draws them): the CSV tables read back, the thinning of long signals, the
// lines a jam shows, the specs' data, the measured layers and the inlined Vega.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/report/case_explorer.hpp"
#include "analysis/report/measured_layers.hpp"
#include "analysis/formats/numeric_csv.hpp"
#include "analysis/report/study_explorer.hpp"
#include "analysis/formats/vega_bundle.hpp"
#include "tests/support/test_helpers.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using jam::testing::io_error_of;
using jam::testing::ScratchDir;

namespace test_report_figures {

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }


TEST(NumericCsv, ReadsColumnsByNameWithEmptyCellsAsNaN) {
  ScratchDir d("numeric_csv");
  write(d.path() / "signal.csv", "time,force,blade_front_x\n0,-0,\n1e-4,2.5e-5,0.0013\n");
  const jam::formats::NumericTable t = jam::formats::read_numeric_csv(d.path() / "signal.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.column("force", "x")[1], 2.5e-5);
  EXPECT_TRUE(std::isnan(t.column("blade_front_x", "x")[0]));
  EXPECT_TRUE(contains(io_error_of([&] { (void)t.column("baseline", d.path() / "signal.csv"); }), "expected a column 'baseline'"));
}

TEST(NumericCsv, BadCellsNameTheFileTheLineAndTheColumn) {
  ScratchDir d("numeric_csv_bad");
  write(d.path() / "a.csv", "time,force\n0,1\n1,abc\n");
  const std::string e = io_error_of([&] { (void)jam::formats::read_numeric_csv(d.path() / "a.csv"); });
  EXPECT_TRUE(contains(e, "a.csv: line 3, column 'force': expected a number, got 'abc'")) << e;
  write(d.path() / "b.csv", "time,force\n0,1,2\n");
  EXPECT_TRUE(contains(io_error_of([&] { (void)jam::formats::read_numeric_csv(d.path() / "b.csv"); }), "b.csv: line 2: expected 2 cells, got 3"));
  EXPECT_TRUE(contains(io_error_of([&] { (void)jam::formats::read_numeric_csv(d.path() / "none.csv"); }), "none.csv: cannot read"));
}

TEST(SamplesToDraw, ALongSignalKeepsEveryPeakAndTheJamsInFull) {
  const std::size_t n = 200'000, bins = 1000;
  std::vector<double> t(n), f(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 1e-6 * static_cast<double>(i);
    f[i] = std::sin(static_cast<double>(i) * 0.01);
  }
  f[123'457] = 40.0;   // a spike outside every jam
  f[77'777] = -40.0;   // and a dip
  const std::vector<std::pair<double, double>> keep{{0.150, 0.151}};  // 1,001 samples kept whole
  const std::vector<std::size_t> k = jam::report::samples_to_draw(t, f, keep, bins);
  EXPECT_LE(k.size(), 3 * bins + 1001 + 4);
  EXPECT_TRUE(std::is_sorted(k.begin(), k.end()));
  EXPECT_EQ(std::adjacent_find(k.begin(), k.end()), k.end());
  EXPECT_TRUE(std::binary_search(k.begin(), k.end(), 123'457u));
  EXPECT_TRUE(std::binary_search(k.begin(), k.end(), 77'777u));
  EXPECT_EQ(k.front(), 0u);
  EXPECT_EQ(k.back(), n - 1);
  std::size_t inside = 0;
  for (std::size_t i : k) inside += t[i] >= 0.150 && t[i] <= 0.151 ? 1 : 0;
  EXPECT_EQ(inside, 1001u);
  // A short signal is drawn whole.
  const std::vector<double> t2(t.begin(), t.begin() + 2000), f2(f.begin(), f.begin() + 2000);
  EXPECT_EQ(jam::report::samples_to_draw(t2, f2, {}, bins).size(), 2000u);
}

TEST(EventLines, AJamShowsItsNumbersInReportUnits) {
  const json e = json::parse(R"({"class": "long", "peak_count": 3, "t_start": 0.0174, "t_end": 0.01814, "t_peak": 0.0178,
    "duration": 0.00074, "peak_force": 1.92e-4, "excess_force": 1.81e-4, "x_layer": 4.2e-4,
    "footprint": {"x_start": 4.1e-4, "x_end": 1.43e-3}, "contact_frames": 2,
    "clusters": [{"particle_ids": [5, 7, 9], "size_ratio": 2.5, "largest_to_gap": 0.8, "persistent": true},
                 {"particle_ids": [1, 2], "size_ratio": 1.1, "largest_to_gap": 0.3, "persistent": false}]})");
  const std::vector<std::string> l = jam::report::event_lines(e, 4);
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0], "jam 4: long, 3 peaks, t = 0.01740 to 0.01814 s (peak at 0.01780 s)");
  EXPECT_EQ(l[1], "duration 0.74 ms, peak 0.192 mN (0.181 mN above the baseline)");
  EXPECT_EQ(l[2], "x_layer 0.420 mm, footprint on the layer 0.410 to 1.430 mm");
  EXPECT_EQ(l[3], "primary chain: 3 particles (ids 5, 7, 9), size ratio 2.50, d_max/gap 0.80, persistent; 2 chains in all");
  const json bare = json::parse(R"({"class": "short", "t_start": 0.1, "t_end": 0.2, "t_peak": 0.15, "duration": 0.1,
    "peak_force": 1.0, "x_layer": null, "clusters": [], "contact_frames": 0})");
  const std::vector<std::string> b = jam::report::event_lines(bare, 0);
  EXPECT_EQ(b[2], "x_layer -: the dump has no blade path");
  EXPECT_EQ(b[3], "no contact frame inside this jam: its chains are not known");
}

TEST(CaseExplorer, TheSpecHoldsEveryJamAndTheBladeRearFace) {
  ScratchDir d("case_explorer");
  const json summary = json::parse(R"({"case": {"blade_thickness": 0.001}, "jamming": {"signal": "base_force_z", "events": [
      {"class": "short", "t_start": 0.01, "t_end": 0.012, "t_peak": 0.011, "duration": 0.002, "peak_force": 3e-4,
       "x_layer": 0.0005, "footprint": {"x_start": 0.0004, "x_end": 0.0009}, "clusters": [], "contact_frames": 0},
      {"class": "long", "t_start": 0.02, "t_end": 0.03, "t_peak": 0.025, "duration": 0.01, "peak_force": 5e-4,
       "x_layer": null, "clusters": [], "contact_frames": 0}]},
    "layer": {"x_min": 0.001, "x_max": 0.003, "y_min": 0.0, "width": 0.0012}})");
  std::string csv = "time,force,baseline,blade_front_x\n";
  for (int i = 0; i <= 400; ++i) csv += std::to_string(i * 1e-4) + ",1e-5,1e-5," + std::to_string(0.0013 + i * 8e-6) + "\n";
  write(d.path() / "analysis" / "signal.csv", csv);
  const json spec = jam::report::case_explorer_spec(d.path(), summary);
  json events, signal;
  for (const json& data : spec["data"]) {
    if (data["name"] == "events") events = data["values"];
    if (data["name"] == "signal") signal = data["values"];
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0]["fp_start"], 0.0004);
  EXPECT_TRUE(events[1]["x_layer"].is_null());
  EXPECT_EQ(events[1]["lines"][0], "jam 1: long, t = 0.02000 to 0.03000 s (peak at 0.02500 s)");
  ASSERT_EQ(signal.size(), 401u);
  // x = U t - th: the blade's rear face, its front less its thickness.
  EXPECT_NEAR(signal[100]["rear_x"].get<double>(), 0.0013 + 100 * 8e-6 - 0.001, 1e-12);
  for (const json& s : spec["signals"])
    if (s["name"] == "layer") {
      EXPECT_TRUE(contains(s["value"]["note"].get<std::string>(), "no layer_render.png"));
    }
  for (const json& s : spec["scales"])
    if (s["name"] == "xs") {
      EXPECT_EQ(s["domain"], json({0.0004, 0.003}));  // the layer and every footprint
    }
  // No signal.csv: an error naming it, for the page's note.
  fs::remove(d.path() / "analysis" / "signal.csv");
  EXPECT_TRUE(contains(io_error_of([&] { (void)jam::report::case_explorer_spec(d.path(), summary); }), "signal.csv: cannot read"));
}

TEST(MeasuredLayers, ReadsNumbersAndLayerImageOutputs) {
  ScratchDir d("measured");
  write(d.path() / "photo1" / "summary.json", R"({"layer": {"empty_area_fraction": 0.41}})");
  write(d.path() / "m.csv", "# bench photos, 2026-11\nbase,gap_height,gap_over_d90,empty_area_fraction,layer_image,source\n"
                            "rough,3.13e-4,,0.58,,photo A\nsmooth,,2.5,,photo1,\n");
  const std::vector<jam::report::MeasuredLayer> m = jam::report::read_measured_layers(d.path() / "m.csv");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].base, "rough");
  EXPECT_DOUBLE_EQ(*m[0].gap_height, 3.13e-4);
  EXPECT_FALSE(m[0].gap_over_d90);
  EXPECT_DOUBLE_EQ(m[0].empty_area_fraction, 0.58);
  EXPECT_EQ(m[0].source, "photo A");
  EXPECT_DOUBLE_EQ(*m[1].gap_over_d90, 2.5);
  EXPECT_DOUBLE_EQ(m[1].empty_area_fraction, 0.41);
  EXPECT_EQ(m[1].source, "photo1");
  const auto back = jam::report::measured_from_json(jam::report::measured_json(m), "study.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].source, "photo1");
  EXPECT_DOUBLE_EQ(*back[1].gap_over_d90, 2.5);
}

TEST(MeasuredLayers, BadRowsNameTheLineAndWhatWasExpected) {
  ScratchDir d("measured_bad");
  auto error_of = [&](const std::string& text) {
    write(d.path() / "m.csv", text);
    return io_error_of([&] { (void)jam::report::read_measured_layers(d.path() / "m.csv"); });
  };
  EXPECT_TRUE(contains(error_of("base,gap_height,empty_area_fraction\nRough,3e-4,0.5\n"),
                       "m.csv:2: column 'base' holds 'Rough', expected rough or smooth"));
  EXPECT_TRUE(contains(error_of("base,gap_height,empty_area_fraction\nrough,3e-4,62\n"), "outside 0..1 (a fraction, not %)"));
  EXPECT_TRUE(contains(error_of("base,gap_height,empty_area_fraction\nrough,300,0.6\n"), "more than 10 cm (SI: metres"));
  EXPECT_TRUE(contains(error_of("base,gap_height,empty_area_fraction,layer_image\nrough,3e-4,0.6,p\n"),
                       "give exactly one of empty_area_fraction and layer_image"));
  EXPECT_TRUE(contains(error_of("base,empty_area_fraction\nrough,0.6\n"), "neither 'gap_height' [m] nor 'gap_over_d90'"));
  EXPECT_TRUE(contains(error_of("base,gap_height,layer_image\nrough,3e-4,nowhere\n"), "nowhere/summary.json: cannot read"));
  EXPECT_TRUE(contains(error_of("base,gap_height,empty_area_fraction\n"), "a header but no measured layer"));
}

TEST(StudyExplorer, SeedsMakeAMeanAndSdAndThePaperIsDrawnInD90) {
  auto point = [](int seed, double x, double empty) {
    jam::report::StudyPoint p;
    p.base = "rough";
    p.name = "case" + std::to_string(seed);
    p.seed = seed;
    p.x = x;
    p.empty = empty;
    p.empty_exact = std::nan("");
    p.phi = std::nan("");
    return p;
  };
  const std::vector<jam::report::StudyPoint> cases{point(1, 1.5, 0.6), point(2, 1.5, 0.7), point(1, 3.0, 0.2)};
  const json spec = jam::report::study_explorer_spec(cases, {{"smooth", "photo 3", 2.0, 0.9}}, true);
  json groups, points, paper, measured;
  for (const json& d : spec["data"]) {
    if (d["name"] == "groups") groups = d["values"];
    if (d["name"] == "cases") points = d["values"];
    if (d["name"] == "paper") paper = d["values"];
    if (d["name"] == "measured") measured = d["values"];
  }
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_DOUBLE_EQ(groups[0]["mean"].get<double>(), 65.0);
  EXPECT_NEAR(groups[0]["hi"].get<double>() - 65.0, std::sqrt(50.0), 1e-12);
  EXPECT_EQ(groups[1]["n"], 1);
  EXPECT_DOUBLE_EQ(points[0]["dx"].get<double>(), -points[1]["dx"].get<double>());  // the two seeds apart
  EXPECT_LT(points[0]["dx"].get<double>(), 0.0);
  EXPECT_EQ(paper.size(), 6u);
  EXPECT_EQ(measured[0]["lines"][1], "source: photo 3");
  // Gaps in um: the paper's values (in D90) cannot be placed, and the legend names only
  // the kinds drawn.
  const json um = jam::report::study_explorer_spec(cases, {}, false);
  for (const json& d : um["data"])
    if (d["name"] == "paper") {
      EXPECT_TRUE(d["values"].empty());
    }
  for (const json& sc : um["scales"])
    if (sc["name"] == "kind") {
      EXPECT_EQ(sc["domain"].size(), 2u);
    }
  for (const json& sc : spec["scales"])
    if (sc["name"] == "kind") {
      EXPECT_EQ(sc["domain"].size(), 5u);
    }
}

TEST(VegaBundle, AMissingLibrarySaysWhatToInstall) {
  ScratchDir d("vega_missing");
  const char* old = std::getenv("JAMSCOPE_VEGA_DIR");
  const std::string saved = old ? old : "";
  ::setenv("JAMSCOPE_VEGA_DIR", d.path().c_str(), 1);
  const jam::formats::VegaBundle b = jam::formats::vega_bundle();
  if (old) ::setenv("JAMSCOPE_VEGA_DIR", saved.c_str(), 1); else ::unsetenv("JAMSCOPE_VEGA_DIR");
  EXPECT_TRUE(b.script.empty());
  EXPECT_TRUE(contains(b.missing, "vega-util.min.js")) << b.missing;
  EXPECT_TRUE(contains(b.missing, "libjs-vega")) << b.missing;
  EXPECT_EQ(jam::formats::script_safe(R"({"note":"a </script> b"})"), R"({"note":"a <\/script> b"})");
}

TEST(VegaBundle, DebiansModulesAreWrappedInDependencyOrder) {
  if (!fs::exists(jam::formats::vega_dir() / "vega-view.min.js")) GTEST_SKIP() << "libjs-vega is not installed";
  const std::string s = jam::formats::vega_bundle().script;
  const auto util = s.find("def('vega-util'"), view = s.find("def('vega-view'"), parser = s.find("def('vega-parser'");
  ASSERT_NE(util, std::string::npos);
  ASSERT_NE(view, std::string::npos);
  EXPECT_LT(util, parser);
  EXPECT_LT(parser, view);
  EXPECT_FALSE(contains(s, "sourceMappingURL"));
  EXPECT_TRUE(contains(s, "return {parse: mods['vega-parser'].parse, View: mods['vega-view'].View};"));
}

}  // namespace test_report_figures
