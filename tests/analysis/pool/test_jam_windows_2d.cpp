// The jam -> empty-patch test in two dimensions and what keeps it honest:
// the blade's cruise read from its path; the union of windows on the torus
// of the mask against a brute-force count; the null calibrated over many
// synthetic null studies (false-positive rate at alpha = 0.05); a narrow
// planted strip behind 2-particle chains found by the pooled 2D test over
// dumps with strong peaks at the blade's start over a full start deposit
// (those peaks get no window), and a matched null set not found; Holm's
// adjustment; the power curve rising with the planted depth.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/pool/jam_layer_power.hpp"
#include "analysis/pool/jam_windows_2d.hpp"
#include "analysis/report/pool_report.hpp"
#include "analysis/pool/pooled.hpp"
#include "analysis/stats/statistics.hpp"
#include "analysis/signal/constant_speed.hpp"
#include "tests/support/synthetic_case.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_jam_windows_2d {

namespace fs = std::filesystem;
using namespace jam;

TEST(ConstantSpeed, RampThenCruiseFoundFromThePath) {
  std::vector<double> t, x;
  for (int i = 0; i <= 600; ++i) {
    t.push_back(1e-4 * i);
    x.push_back(testcase::path_x(true, 1e-3, t.back()));
  }
  const auto c = signal::cruise_start(t, x);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->speed, testcase::speed, 1e-9);
  // The ramp ends at lift + accel = 30 ms; within 1 % of U from 29.8 ms on.
  EXPECT_GE(c->time, 0.0298 - 1e-12);
  EXPECT_LE(c->time, 0.0300 + 1e-12);

  std::vector<double> steady(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) steady[i] = 2e-3 + 0.08 * t[i];
  ASSERT_TRUE(signal::cruise_start(t, steady));
  EXPECT_DOUBLE_EQ(signal::cruise_start(t, steady)->time, 0.0);

  const std::vector<double> still(t.size(), 1e-3);
  EXPECT_FALSE(signal::cruise_start(t, still));
  const std::vector<double> back{0.0, 0.0};
  EXPECT_THROW(signal::cruise_start(t, back), std::invalid_argument);
  std::vector<double> t_bad = t;
  t_bad[5] = t_bad[4];
  EXPECT_THROW(signal::cruise_start(t_bad, steady), std::invalid_argument);
}

// Holes (discs of 1-4 px) at random, none on the first `full` columns (a full start deposit).
std::vector<std::uint8_t> random_holes(int nx, int ny, double empty_share, std::mt19937_64& rng, int full = 0) {
  std::vector<std::uint8_t> e(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  std::size_t count = 0;
  const auto target = static_cast<std::size_t>(empty_share * static_cast<double>(e.size()));
  while (count < target) {
    const int cx = full + static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(nx - full)));
    const int cy = static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(ny)));
    const int r = 1 + static_cast<int>(stats::index_below(rng, 4));
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy) {
        if (dx * dx + dy * dy > r * r) continue;
        const int i = cx + dx, j = ((cy + dy) % ny + ny) % ny;
        if (i < full || i >= nx) continue;
        std::uint8_t& v = e[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)];
        if (!v) ++count;
        v = 1;
      }
  }
  return e;
}

std::vector<pool::PixelWindow> random_windows(int nx, int ny, std::size_t n, std::mt19937_64& rng) {
  std::vector<pool::PixelWindow> w;
  for (std::size_t k = 0; k < n; ++k) {
    pool::PixelWindow p;
    p.cols = 20 + static_cast<int>(stats::index_below(rng, 21));
    p.i0 = static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(nx - p.cols + 1)));
    const bool whole = stats::index_below(rng, 5) == 0;
    p.rows = whole ? ny : 9;
    p.j0 = whole ? 0 : static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(ny)));
    w.push_back(p);
  }
  return w;
}

TEST(JamWindows2D, UnionOnTheTorusMatchesABruteForceCount) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int nx = 40 + static_cast<int>(stats::index_below(rng, 40)), ny = 10 + static_cast<int>(stats::index_below(rng, 20));
    const bool periodic = trial % 2 == 0;
    const std::vector<std::uint8_t> empty = random_holes(nx, ny, 0.3, rng);
    const pool::EmptyField f = pool::EmptyField::from_empty(nx, ny, periodic, empty);
    std::vector<pool::PixelWindow> w;
    for (int k = 0; k < 1 + trial % 5; ++k) {
      pool::PixelWindow p;
      p.cols = 1 + static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(nx / 2)));
      p.i0 = static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(nx)));  // may wrap
      p.rows = 1 + static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(ny)));
      p.j0 = static_cast<int>(stats::index_below(rng, static_cast<std::size_t>(ny))) - (periodic ? 0 : p.rows / 2);
      w.push_back(p);
    }
    std::vector<std::uint8_t> inside(empty.size(), 0);
    for (const auto& p : w)
      for (int a = 0; a < p.cols; ++a)
        for (int b = 0; b < p.rows; ++b) {
          int j = p.j0 + b;
          if (periodic || p.rows >= ny) {
            j = ((j % ny) + ny) % ny;
          } else if (j < 0 || j >= ny) {
            continue;
          }
          inside[static_cast<std::size_t>(j) * nx + static_cast<std::size_t>((p.i0 + a) % nx)] = 1;
        }
    double e_in = 0, n_in = 0, e_out = 0, n_out = 0;
    for (std::size_t k = 0; k < empty.size(); ++k) (inside[k] ? e_in : e_out) += empty[k], (inside[k] ? n_in : n_out) += 1;
    const auto io = pool::inside_outside_2d(f, w);
    if (n_in == 0 || n_out == 0) {
      EXPECT_FALSE(io);
      continue;
    }
    ASSERT_TRUE(io) << trial;
    EXPECT_NEAR(io->first, e_in / n_in, 1e-12) << trial;
    EXPECT_NEAR(io->second, e_out / n_out, 1e-12) << trial;
  }
}

TEST(JamWindows2D, NullIsCalibratedOverSyntheticNullStudies) {
  // 1000 studies of 8 layers with random holes (and a full first tenth, as
  // a start deposit) and jams at random places, independent of the holes:
  // the pooled test must reject at alpha = 0.05 about 5 % of the time
  // (0.03 .. 0.07).
  constexpr int studies = 1000, cases = 8, nx = 160, ny = 60;
  constexpr std::size_t permutations = 199;
  std::mt19937_64 rng(2026);
  int rejected = 0, rejected_01 = 0;
  for (int s = 0; s < studies; ++s) {
    std::vector<pool::CaseNull> nulls;
    std::vector<std::string> notes;
    for (int c = 0; c < cases; ++c) {
      const double share = 0.2 + 0.3 * static_cast<double>(stats::index_below(rng, 1000)) / 1000.0;
      const pool::EmptyField f = pool::EmptyField::from_empty(nx, ny, true, random_holes(nx, ny, share, rng, nx / 10));
      const std::vector<pool::PixelWindow> w = random_windows(nx, ny, 3 + stats::index_below(rng, 5), rng);
      if (auto n = pool::pixel_case_null(f, w, permutations, rng, "c" + std::to_string(c), "rough", notes))
        nulls.push_back(std::move(*n));
    }
    std::vector<const pool::CaseNull*> all;
    for (const auto& n : nulls) all.push_back(&n);
    const auto r = pool::combine_case_nulls(all, 1, "test");
    ASSERT_TRUE(r);
    rejected += r->p_value < 0.05 ? 1 : 0;
    rejected_01 += r->p_value < 0.01 ? 1 : 0;
  }
  const double rate = static_cast<double>(rejected) / studies;
  EXPECT_GE(rate, 0.03);
  EXPECT_LE(rate, 0.07);
  EXPECT_LE(static_cast<double>(rejected_01) / studies, 0.025);
  std::printf("null studies: %d of %d rejected at 0.05 (%.3f), %d at 0.01\n", rejected, studies, rate, rejected_01);
}

// Planted strips: single pixels thinned to their share, or whole blocks emptied or kept.
TEST(JamWindows2D, PlantedStripsEmptyTheirShareOfTheCover) {
  const int nx = 100, ny = 50;
  std::vector<std::uint8_t> empty(static_cast<std::size_t>(nx) * ny, 0);
  for (std::size_t k = 0; k < empty.size(); k += 3) empty[k] = 1;
  const std::vector<pool::PixelWindow> w{{80, 40, 35, 30}};  // wraps in x and in y
  std::mt19937_64 rng(5);
  std::vector<std::uint8_t> planted = empty;
  pool::plant_strips(planted, nx, ny, true, w, 0.5, 1, rng);
  std::size_t covered = 0, emptied = 0, outside_changed = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * nx + i;
      const bool in = ((i - 80 + nx) % nx) < 40 && ((j - 35 + ny) % ny) < 30;
      if (!in) {
        outside_changed += planted[k] != empty[k];
        continue;
      }
      if (!empty[k]) {
        ++covered;
        emptied += planted[k];
      }
    }
  EXPECT_EQ(outside_changed, 0u);
  EXPECT_NEAR(static_cast<double>(emptied) / static_cast<double>(covered), 0.5, 0.06);
  std::vector<std::uint8_t> all = empty;
  pool::plant_strips(all, nx, ny, true, w, 1.0, 7, rng);
  const pool::EmptyField f = pool::EmptyField::from_empty(nx, ny, true, all);
  EXPECT_DOUBLE_EQ(pool::inside_outside_2d(f, w)->first, 1.0);
  // Blocks of 10 x 10 px: each emptied whole or left whole; about half of the 12 are.
  std::vector<std::uint8_t> blocks(empty.size(), 0);
  const std::vector<pool::PixelWindow> aligned{{0, 40, 0, 30}};
  pool::plant_strips(blocks, nx, ny, true, aligned, 0.5, 10, rng);
  std::size_t whole = 0;
  for (int bi = 0; bi < 4; ++bi)
    for (int bj = 0; bj < 3; ++bj) {
      std::size_t n = 0;
      for (int i = 10 * bi; i < 10 * bi + 10; ++i)
        for (int j = 10 * bj; j < 10 * bj + 10; ++j) n += blocks[static_cast<std::size_t>(j) * nx + i];
      EXPECT_TRUE(n == 0 || n == 100) << "block " << bi << "," << bj << " partly emptied";
      whole += n == 100;
    }
  EXPECT_GE(whole, 2u);
  EXPECT_LE(whole, 10u);
}

TEST(PoolStatistics, HolmAdjustsStepDown) {
  const std::vector<double> p{0.01, 0.04, 0.03, std::nan(""), 0.5};
  const std::vector<double> q = pool::holm_adjust(p);
  EXPECT_DOUBLE_EQ(q[0], 0.04);   // 4 x 0.01
  EXPECT_DOUBLE_EQ(q[2], 0.09);   // 3 x 0.03
  EXPECT_DOUBLE_EQ(q[1], 0.09);   // 2 x 0.04 = 0.08, but never below the step before
  EXPECT_DOUBLE_EQ(q[4], 0.5);
  EXPECT_TRUE(std::isnan(q[3]));
}

fs::path analysed(const fs::path& dir, const std::string& name, const testcase::CaseOptions& o) {
  const testcase::SyntheticCase c = testcase::make_case(o);
  fs::create_directories(dir / name);
  const std::string dump = testcase::write_case(c, (dir / name / "run.h5").string());
  pipeline::OutputOptions opt;
  opt.plot = false;
  pipeline::AnalysisParams params;
  params.layer.pixel_size = 10e-6;
  pipeline::analyse_to_directory(dump, dir / name / "analysis", params, opt);
  return dir / name / "analysis";
}

std::vector<fs::path> strip_cases(const fs::path& dir, double remove, std::uint32_t seed0) {
  std::vector<fs::path> out;
  for (std::uint32_t k = 0; k < 8; ++k) {
    testcase::CaseOptions o;
    o.seed = seed0 + k;
    o.layer_width = 3e-3;
    o.chains = true;
    o.random_chain_y = true;
    o.long_fraction = 0.0;  // 2-particle chains through short jams
    o.strip_half_width = 0.2e-3;
    o.mark_remove = remove;
    o.start_phase = true;
    out.push_back(analysed(dir, "strip" + std::to_string(k), o));
  }
  return out;
}

pool::PoolParams strip_params() {
  pool::PoolParams p;
  p.correlation.permutations = 1999;
  p.lag.permutations = 49;
  p.permutations = 499;
  p.power.resamples = 100;
  p.power.permutations = 199;
  return p;
}

TEST(JamWindows2D, NarrowStripBehindChainsFoundAndStartPeaksGetNoWindow) {
  const jam::testing::ScratchDir scratch("pool_strip");
  const pool::PoolInputs in = pool::read_pool_inputs(strip_cases(scratch.path() / "link", 0.3, 700));
  ASSERT_EQ(in.cases.size(), 8u);
  std::size_t early = 0;
  for (const pool::PoolCase& c : in.cases) {
    ASSERT_TRUE(c.constant_speed_time);
    EXPECT_NEAR(*c.constant_speed_time, testcase::cruise_time(true), 1e-3);
    EXPECT_GE(c.events_before_constant_speed(), 1u) << c.name << ": the start peaks are found";
    early += c.events_before_constant_speed();
    // No window is left on the start deposit.
    for (const pool::PlacedEvent& e : pool::case_placed_events(c, jam_layer::WindowMode::footprint, std::nullopt))
      EXPECT_FALSE(c.events[e.event].before_constant_speed);
    const pool::CaseWindows2D w = pool::case_windows_2d(c, pool::Windows2DParams{});
    EXPECT_FALSE(w.windows.empty());
    EXPECT_LE(2 * w.whole_width, w.windows.size()) << c.name << ": most jams have their chain's base point";
  }
  const pool::PooledResult r = pool::pool_cases(in, strip_params());
  ASSERT_TRUE(r.correlation.overall);
  EXPECT_LT(r.correlation.overall->p_value, 0.01);
  EXPECT_GT(r.correlation.overall->mean_effect, 0.0);
  // The width-averaged test on the same windows sees a fraction of the contrast.
  ASSERT_TRUE(r.correlation_width_averaged.overall);
  EXPECT_LT(r.correlation_width_averaged.overall->mean_effect, 0.5 * r.correlation.overall->mean_effect);

  std::printf("strip link: 2D p %.4g, mean %.2f points; width-averaged p %.4g, mean %.2f points; %zu start events\n",
              r.correlation.overall->p_value, 100 * r.correlation.overall->mean_effect,
              r.correlation_width_averaged.overall->p_value, 100 * r.correlation_width_averaged.overall->mean_effect,
              early);
  const report::PoolFiles f = report::write_pool_outputs(scratch.path() / "pooled", r, "strip test");
  std::ifstream js(f.json);
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["events_before_constant_speed"].get<std::size_t>(), early);
  // Each case judged on its own signal's noise: the pool says so.
  EXPECT_EQ(j["jam_scale"]["scales"], nlohmann::json::array({"signal"}));
  EXPECT_FALSE(j["jam_scale"]["one_sigma_for_all"].get<bool>());
  EXPECT_LT(j["jam_scale"]["noise_min"].get<double>(), j["jam_scale"]["noise_max"].get<double>());
  EXPECT_EQ(j["cases"][0]["threshold_scale"], "signal");
  EXPECT_TRUE(j["correlation_width_averaged"].contains("p_value"));
  bool adjusted = false;
  for (const auto& v : j["verdicts"]) {
    for (const char* k : {"test", "n", "effect", "p_value", "p_adjusted", "interval_95"}) EXPECT_TRUE(v.contains(k)) << k;
    adjusted = adjusted || !v["p_adjusted"].is_null();
    if (!v["p_adjusted"].is_null()) {
      EXPECT_GE(v["p_adjusted"].get<double>(), v["p_two_sided"].get<double>() - 1e-15);
    }
  }
  EXPECT_TRUE(adjusted);
  ASSERT_FALSE(j["power"]["curves"].empty());
  const auto& curve = j["power"]["curves"][0];
  EXPECT_EQ(curve["group"], "all");
  const auto& by_depth = curve["by_depth"];
  ASSERT_EQ(by_depth.size(), 3u);
  // Deeper strips are easier to see; at full depth 8 cases see them.
  const std::size_t given = [&] {
    const auto& counts = curve["case_counts"];
    for (std::size_t i = 0; i < counts.size(); ++i)
      if (counts[i].get<std::size_t>() == 8u) return i;
    return counts.size();
  }();
  ASSERT_LT(given, curve["case_counts"].size());
  EXPECT_LE(by_depth[0]["detection_rate"][given].get<double>(), by_depth[2]["detection_rate"][given].get<double>());
  EXPECT_GE(by_depth[2]["detection_rate"][given].get<double>(), 0.8);
  ASSERT_FALSE(curve["min_detectable_depth"].is_null());

  // The matched null: the same cases without the strips.
  const pool::PooledResult n =
      pool::pool_cases(pool::read_pool_inputs(strip_cases(scratch.path() / "null", 0.0, 700)), strip_params());
  ASSERT_TRUE(n.correlation.overall);
  EXPECT_GT(n.correlation.overall->p_value, 0.05);
  std::printf("matched null: 2D p %.4g, mean %.2f points\n", n.correlation.overall->p_value,
              100 * n.correlation.overall->mean_effect);
}

}  // namespace test_jam_windows_2d
