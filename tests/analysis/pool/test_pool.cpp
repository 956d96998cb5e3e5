// jamscope pool on synthetic spreading cases written as dumps by the test
// suite, analysed by `jamscope analyse`'s library function and pooled from the
// analysis folders: a weak planted jam -> empty-layer link that single cases
// miss but the pooled test finds; no link, no finding; the lag scan's maximum
// at the planted offset; a planted size-ratio/duration relation recovered;
// the bad inputs each named and left out.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/report/pool_report.hpp"
#include "analysis/pool/pooled.hpp"
#include "analysis/stats/statistics.hpp"
#include "sim/schema/errors.hpp"
#include "tests/support/synthetic_case.hpp"
#include "tests/support/test_helpers.hpp"

namespace test_pool {

namespace fs = std::filesystem;
using namespace jam;
using jam::testcase::CaseOptions;

// Writes the case's dump and analyses it into DIR/NAME/analysis; returns that folder.
fs::path analysed(const fs::path& dir, const std::string& name, const CaseOptions& o,
                  testcase::SyntheticCase* out = nullptr) {
  const testcase::SyntheticCase c = testcase::make_case(o);
  fs::create_directories(dir / name);
  const std::string dump = testcase::write_case(c, (dir / name / "run.h5").string());
  pipeline::OutputOptions opt;
  opt.plot = false;
  pipeline::analyse_to_directory(dump, dir / name / "analysis", pipeline::AnalysisParams{}, opt);
  if (out) *out = c;
  return dir / name / "analysis";
}

pool::PoolParams quick_params() {
  pool::PoolParams p;
  p.correlation.mode = jam_layer::WindowMode::footprint;
  p.lag.permutations = 49;
  p.permutations = 1999;
  return p;
}

bool any_note(const std::vector<std::string>& notes, const std::string& a, const std::string& b) {
  for (const std::string& n : notes)
    if (n.find(a) != std::string::npos && n.find(b) != std::string::npos) return true;
  return false;
}

std::vector<fs::path> cases(const fs::path& dir, std::size_t count, double mark_drop, std::uint32_t seed0) {
  std::vector<fs::path> out;
  for (std::size_t k = 0; k < count; ++k) {
    CaseOptions o;
    o.seed = seed0 + static_cast<std::uint32_t>(k);
    o.base = k % 2 == 0 ? "rough" : "smooth";
    o.mark_drop = mark_drop;
    out.push_back(analysed(dir, "case" + std::to_string(k), o));
  }
  return out;
}

TEST(Pool, WeakLinkMissedByCasesFoundByThePool) {
  const jam::testing::ScratchDir scratch("pool_weak");
  const pool::PoolInputs in = pool::read_pool_inputs(cases(scratch.path(), 10, 0.06, 100));
  ASSERT_EQ(in.cases.size(), 10u);
  const pool::PooledResult r = pool::pool_cases(in, quick_params());
  ASSERT_TRUE(r.correlation.overall);
  const pool::PooledContrast& c = *r.correlation.overall;
  EXPECT_EQ(c.cases, 10u);
  std::size_t significant = 0;
  for (const pool::CaseContrast& k : c.per_case) significant += k.p_value < 0.05 ? 1u : 0u;
  EXPECT_LT(significant, c.per_case.size()) << "every single case is significant: the link is not weak";
  EXPECT_LT(c.p_value, 0.01);
  EXPECT_GT(c.statistic, 0.0);
  EXPECT_GT(c.mean_effect, 0.0);
  ASSERT_TRUE(c.interval);
  EXPECT_LT(c.interval->first, c.mean_effect);
  EXPECT_GT(c.interval->second, c.mean_effect);
  ASSERT_EQ(r.correlation.by_base.size(), 2u);
  EXPECT_EQ(r.correlation.by_base.at("rough").cases, 5u);
  // Both bases pooled is reported, not a claim (the per-base lines are the claims).
  EXPECT_EQ(r.verdicts.front().verdict, "reported");

  // The whole output: pooled.json with the documented keys, and the page.
  const fs::path out = scratch.path() / "pooled";
  const report::PoolFiles f = report::write_pool_outputs(out, r, "test");
  std::ifstream js(f.json);
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["schema"], "jamscope.pooled/1");
  for (const char* k : {"p_value", "statistic", "method", "cases", "windows", "by_base"})
    EXPECT_TRUE(j["correlation"].contains(k)) << k;
  EXPECT_TRUE(j["correlation"]["by_base"].contains("smooth"));
  for (const char* k : {"lag_scan", "stability", "large_particles", "regime", "verdicts"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["regime"].size(), 10u);
  EXPECT_EQ(j["jam_rate"]["label_arrangements"], 252.0);  // C(10, 5): one gap, 5 cases per base
  EXPECT_GT(fs::file_size(f.html), 20000u);  // four figures embedded
}

// Two rough and two smooth cases at one gap allow C(4, 2) = 6 arrangements
// of the base labels: no outcome of the jam-rate test gets below a two-sided
// p of 1/3, so the claim is not testable here, and out of the Holm family.
TEST(Pool, AClaimTheDesignCannotDecideIsNotTestable) {
  const jam::testing::ScratchDir scratch("pool_design");
  const pool::PooledResult r = pool::pool_cases(pool::read_pool_inputs(cases(scratch.path(), 4, 0.0, 500)), quick_params());
  EXPECT_DOUBLE_EQ(r.jam_rate.arrangements, 6.0);
  const pool::Verdict& v = r.verdicts.back();
  ASSERT_EQ(v.claim, "A rough base jams more often than a smooth one at the same gap");
  EXPECT_EQ(v.verdict, "not testable");
  EXPECT_NE(v.detail.find("smallest two-sided p these cases allow is 0.33"), std::string::npos) << v.detail;
  EXPECT_FALSE(v.p_adjusted);
  ASSERT_TRUE(v.p_value);  // the p is still given
}

TEST(Pool, NoLinkNoFinding) {
  const jam::testing::ScratchDir scratch("pool_none");
  const pool::PoolInputs in = pool::read_pool_inputs(cases(scratch.path(), 10, 0.0, 300));
  const pool::PooledResult r = pool::pool_cases(in, quick_params());
  ASSERT_TRUE(r.correlation.overall);
  EXPECT_GT(r.correlation.overall->p_value, 0.05);
  EXPECT_NE(r.verdicts.front().verdict, "supported");
}

TEST(Pool, LagScanPeaksAtThePlantedOffset) {
  const jam::testing::ScratchDir scratch("pool_lag");
  std::vector<fs::path> dirs;
  for (std::uint32_t k = 0; k < 4; ++k) {
    CaseOptions o;
    o.seed = 500 + k;
    o.mark_offset = 1.0e-3;
    o.mark_drop = 0.5;
    o.x_rear_max = testcase::layer_x1 - 1.4e-3;
    dirs.push_back(analysed(scratch.path(), "lag" + std::to_string(k), o));
  }
  pool::PoolParams p = quick_params();
  p.lag.permutations = 299;
  const pool::PooledResult r = pool::pool_cases(pool::read_pool_inputs(dirs), p);
  ASSERT_TRUE(r.lag.overall);
  EXPECT_NEAR(r.lag.overall->lag_of_max, 1.0e-3, 0.2e-3);
  EXPECT_LT(r.lag.overall->p_max, 0.05);
  EXPECT_GT(r.lag.overall->r_max, r.lag.overall->band_hi[static_cast<std::size_t>(
                                      std::lround((r.lag.overall->lag_of_max + r.lag.max_lag) / r.lag.bin))]);
  EXPECT_NEAR(r.lag.max_lag, 3e-3, r.lag.bin);  // whole bins
  EXPECT_NEAR(r.lag.overall->lag.front(), -r.lag.overall->lag.back(), 1e-12);

  // The power: it grows with the planted r (0.64 at r = 0.3 on these four
  // layers of 8 mm) and the realised r follows the planted one; with
  // nothing planted at most alpha pass (fewer: the maximum must also fall
  // under the blade).
  ASSERT_TRUE(r.lag_power);
  EXPECT_EQ(r.lag_power->cases, 4u);
  for (std::size_t k = 0; k < r.lag_power->effects.size(); ++k) {
    EXPECT_NEAR(r.lag_power->realised[k], r.lag_power->effects[k], 0.05) << r.lag_power->effects[k];
    if (k > 0) {
      EXPECT_GE(r.lag_power->detection[k], r.lag_power->detection[k - 1] - 0.1);
    }
  }
  EXPECT_GT(r.lag_power->detection.back(), r.lag_power->detection.front() + 0.4);
  bool clause = false;
  for (const pool::Verdict& v : r.verdicts) clause |= v.detail.find("power on these profiles") != std::string::npos;
  EXPECT_TRUE(clause);
  const pool::PoolInputs in = pool::read_pool_inputs(dirs);
  std::vector<const pool::PoolCase*> cases;
  for (const pool::PoolCase& c : in.cases) cases.push_back(&c);
  pool::LagPowerParams none;
  none.rs = {0.0};
  none.plantings = 400;
  const auto size = pool::lag_scan_power(cases, p.lag, none);
  ASSERT_TRUE(size);
  EXPECT_LE(size->detection[0], 0.05 + 0.025);  // binomial SE 0.011
}

TEST(Pool, PlantedSizeRatioDurationRelationIsRecovered) {
  const jam::testing::ScratchDir scratch("pool_stability");
  std::vector<fs::path> related, unrelated;
  std::vector<testcase::SyntheticCase> truth(6);
  for (std::uint32_t k = 0; k < 6; ++k) {
    CaseOptions o;
    o.seed = 700 + k;
    o.chains = true;
    o.jams = 7;
    related.push_back(analysed(scratch.path(), "rel" + std::to_string(k), o, &truth[k]));
    o.ratio_per_ms = -1.0;
    unrelated.push_back(analysed(scratch.path(), "unrel" + std::to_string(k), o));
  }
  const pool::PoolInputs in = pool::read_pool_inputs(related);
  // Each event's primary chain is the planted one.
  std::size_t matched = 0;
  for (std::size_t k = 0; k < in.cases.size(); ++k)
    for (const pool::PoolEvent& e : in.cases[k].events) {
      ASSERT_TRUE(e.primary) << in.cases[k].name << " at " << e.t_peak;
      for (const testcase::PlantedJam& j : truth[k].jams)
        if (std::abs(j.t_mid - e.t_peak) < 0.5 * j.duration) {
          EXPECT_EQ(e.primary->ids, j.chain_ids);
          EXPECT_NEAR(e.primary->size_ratio, j.size_ratio, 1e-9);
          ++matched;
        }
    }
  EXPECT_EQ(matched, 6u * 7u);
  const pool::PooledResult r = pool::pool_cases(in, quick_params());
  const pool::Stability& s = r.stability;
  EXPECT_EQ(s.points.size(), 42u);
  EXPECT_GT(s.rho, 0.6);
  EXPECT_LT(s.p_rho, 0.01);
  EXPECT_GT(s.n_long, 5u);
  EXPECT_GT(s.n_short, 5u);
  EXPECT_GT(s.median_long, s.median_short);
  EXPECT_LT(s.p_long_larger, 0.01);
  // Each stability verdict says what its test could have seen in these events.
  ASSERT_EQ(r.stability_power.curves.size(), 3u);
  std::size_t with_power = 0;
  for (const pool::Verdict& v : r.verdicts)
    if (v.detail.find("power on these events") != std::string::npos) ++with_power;
  EXPECT_EQ(with_power, 3u);

  const pool::PooledResult u = pool::pool_cases(pool::read_pool_inputs(unrelated), quick_params());
  // No relation planted: nothing strong found (rho 0.17, p 0.06 for these seeds).
  EXPECT_GT(u.stability.p_rho, 0.01);
  EXPECT_LT(std::abs(u.stability.rho), 0.4);
}

TEST(Pool, BadInputsAreNamedAndLeftOut) {
  const jam::testing::ScratchDir scratch("pool_bad");
  const fs::path& d = scratch.path();
  const std::vector<fs::path> good = cases(d, 2, 0.0, 900);
  // No summary.json at all.
  fs::create_directories(d / "empty");
  // Another schema version.
  fs::create_directories(d / "old/analysis");
  std::ofstream(d / "old/analysis/summary.json") << R"({"schema": "jamscope.summary/0", "case": {}})";
  // No layer.
  fs::create_directories(d / "nolayer");
  {
    std::ifstream in(good[0] / "summary.json");
    nlohmann::json s = nlohmann::json::parse(in);
    s["layer"]["empty_area_fraction"] = nullptr;
    std::ofstream(d / "nolayer/summary.json") << s.dump();
  }
  // No jams: a case of its own with none planted.
  CaseOptions quiet;
  quiet.seed = 950;
  quiet.jams = 0;
  const fs::path nojams = analysed(d, "nojams", quiet);

  const pool::PoolInputs in = pool::read_pool_inputs({good[0], d / "empty", d / "old", d / "nolayer", nojams});
  EXPECT_TRUE(any_note(in.notes, (d / "empty").string(), "no summary.json"));
  EXPECT_TRUE(any_note(in.notes, "old", "schema: expected \"jamscope.summary/1\""));
  EXPECT_TRUE(any_note(in.notes, "nolayer", "no layer"));
  EXPECT_TRUE(any_note(in.notes, "nojams", "no jams"));
  ASSERT_EQ(in.cases.size(), 2u);  // the good one and the one without jams

  const pool::PooledResult r = pool::pool_cases(in, quick_params());
  EXPECT_EQ(r.correlation.overall->cases, 1u);  // the case without jams has no window
  EXPECT_EQ(r.regimes.size(), 2u);
  EXPECT_EQ(r.regimes[1].regime, "free flow");  // no jam on the layer

  // Fewer than 2 usable cases: an error that lists why, and nothing written.
  const pool::PoolInputs one = pool::read_pool_inputs({good[1], d / "empty", d / "old"});
  const std::string msg = jam::testing::io_error_of([&] { pool::pool_cases(one, quick_params()); });
  EXPECT_NE(msg.find("expected at least 2 usable cases, got 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no summary.json"), std::string::npos) << msg;
  EXPECT_THROW(pool::read_pool_inputs({d / "does-not-exist"}), IoError);

  // A damaged CSV is named with its line and column.
  std::ofstream(good[1] / "layer_columns.csv", std::ios::app) << "0.0091,not-a-number\n";
  const pool::PoolInputs damaged = pool::read_pool_inputs({good[1]});
  EXPECT_TRUE(any_note(damaged.notes, "layer_columns.csv: line", "column 'empty_fraction': expected a number"));
}

TEST(Pool, StudyFolderPoolsEveryCase) {
  const jam::testing::ScratchDir scratch("pool_study");
  cases(scratch.path() / "cases", 3, 0.0, 1100);
  const pool::PoolInputs in = pool::read_pool_inputs({scratch.path()});
  EXPECT_EQ(in.cases.size(), 3u);
  EXPECT_EQ(in.cases[0].name, "case0");  // no case.json: the folder's name
  // A case reached twice (the study and one of its cases, with a trailing slash) counts once.
  const pool::PoolInputs twice =
      pool::read_pool_inputs({scratch.path(), fs::path(scratch.path() / "cases" / "case1" / "analysis").string() + "/"});
  EXPECT_EQ(twice.cases.size(), 3u);
  EXPECT_TRUE(any_note(twice.notes, "case1", "given twice"));
}

// Which chain is primary is read from the chains' own numbers, whatever their order in
// the file (a summary written before clusters[0] was the primary chain).
TEST(Pool, PrimaryChainReadByItsBottleneckWhateverTheOrder) {
  const jam::testing::ScratchDir scratch("pool_order");
  CaseOptions o;
  o.seed = 1200;
  o.chains = true;
  o.jams = 3;
  const fs::path a = analysed(scratch.path(), "ordered", o);
  nlohmann::json s;
  {
    std::ifstream in(a / "summary.json");
    s = nlohmann::json::parse(in);
  }
  nlohmann::json& e = s["jamming"]["events"][0];
  ASSERT_FALSE(e["clusters"].empty());
  nlohmann::json decoy = e["clusters"][0];
  decoy["particle_ids"] = {1, 2};
  decoy["bottleneck_force"] = 0.5 * decoy["bottleneck_force"].get<double>();
  decoy["size_ratio"] = 9.0;
  e["clusters"].insert(e["clusters"].begin(), decoy);  // a weaker chain listed first
  ASSERT_TRUE(e["peak_chain"].is_number_integer());
  // A summary from before peak_chain: the strongest bottleneck is the primary chain.
  nlohmann::json old_summary = s;
  old_summary["jamming"]["events"][0].erase("peak_chain");
  std::ofstream(a / "summary.json") << old_summary.dump();
  {
    const pool::PoolInputs in = pool::read_pool_inputs({a});
    ASSERT_EQ(in.cases.size(), 1u);
    ASSERT_TRUE(in.cases[0].events[0].primary);
    EXPECT_NE(in.cases[0].events[0].primary->size_ratio, 9.0);
    EXPECT_FALSE(in.cases[0].events[0].primary_at_peak);
    EXPECT_EQ(in.cases[0].events[0].chains, 2u);
  }
  // With peak_chain the chain of the frame nearest the peak, whatever its bottleneck.
  e["peak_chain"] = 0;
  std::ofstream(a / "summary.json") << s.dump();
  {
    const pool::PoolInputs in = pool::read_pool_inputs({a});
    ASSERT_TRUE(in.cases[0].events[0].primary);
    EXPECT_EQ(in.cases[0].events[0].primary->size_ratio, 9.0);
    EXPECT_TRUE(in.cases[0].events[0].primary_at_peak);
  }
  // An index past the clusters is named.
  e["peak_chain"] = 5;
  std::ofstream(a / "summary.json") << s.dump();
  EXPECT_TRUE(any_note(pool::read_pool_inputs({a}).notes, "peak_chain", "an index into clusters"));
}

// The regime rule on its edges: nothing deposited is full slip; jams that cannot be
// placed leave the regime unknown rather than free flow.
TEST(Pool, RegimeEdges) {
  pool::PoolCase c;
  c.name = "edge";
  c.x_min = 0.0;
  c.x_max = 8e-3;
  c.empty_fraction = 1.0;
  c.bin_lo = {0.0, 4e-3};
  c.bin_hi = {4e-3, 8e-3};
  c.bin_volume = {0.0, 0.0};
  c.signal_available = true;
  EXPECT_EQ(pool::case_regime(c, {}).regime, "full slip");
  c.empty_fraction = 0.6;
  c.bin_volume = {1e-5, 1e-5};  // uniform: not front-loaded
  pool::PoolEvent unplaced;
  c.events = {unplaced};
  const pool::CaseRegime r = pool::case_regime(c, {});
  EXPECT_EQ(r.regime, "unknown");
  EXPECT_TRUE(std::isnan(r.jam_rate));
  c.events[0].x_layer = 4e-3;
  EXPECT_EQ(pool::case_regime(c, {}).regime, "jamming-limited");
  c.events.clear();
  EXPECT_EQ(pool::case_regime(c, {}).regime, "free flow");
  c.bin_volume = {3e-5, 1e-6};  // most on the first 4 mm, and < 50 % covered
  c.bin_hi = {2e-3, 8e-3};
  c.bin_lo = {0.0, 2e-3};
  EXPECT_EQ(pool::case_regime(c, {}).regime, "full slip");
}

TEST(Pool, BadParametersAreNamed) {
  pool::PoolParams p;
  p.alpha = std::numeric_limits<double>::quiet_NaN();
  p.lag.max_lag = -1.0;
  const auto problems = pool::check_pool_params(p);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].rfind("--alpha:", 0), 0u);
  EXPECT_EQ(problems[1].rfind("--max-lag:", 0), 0u);
  EXPECT_TRUE(pool::check_pool_params(pool::PoolParams{}).empty());
}

// ------------------------------------------------------------------ statistics

TEST(PoolStatistics, RanksTestsAndIntervals) {
  using namespace jam::stats;
  const std::vector<double> v{3.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(ranks(v), (std::vector<double>{3.5, 1.0, 3.5, 2.0}));
  const std::vector<double> x{1, 2, 3, 4, 5}, y{2, 4, 6, 8, 100};
  EXPECT_DOUBLE_EQ(spearman(x, y), 1.0);
  EXPECT_NEAR(pearson(x, std::vector<double>{5, 4, 3, 2, 1}), -1.0, 1e-15);
  // U of {4, 5} against {1, 2, 3}: every pair a > b.
  EXPECT_DOUBLE_EQ(mann_whitney_u(std::vector<double>{4, 5}, std::vector<double>{1, 2, 3}), 6.0);
  EXPECT_DOUBLE_EQ(mann_whitney_u(std::vector<double>{2}, std::vector<double>{2}), 0.5);
  // Type-7 quantiles, as numpy's default.
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3.0);
  // Fisher: one p alone is itself; k p-values of 1 give 1.
  EXPECT_NEAR(fisher_combined_p(std::vector<double>{0.2}), 0.2, 1e-12);
  EXPECT_NEAR(fisher_combined_p(std::vector<double>{1.0, 1.0, 1.0}), 1.0, 1e-12);
  // Chi-square with 4 dof at X = -2 ln(0.1 * 0.1) = 9.2103: upper tail 0.0559.
  EXPECT_NEAR(fisher_combined_p(std::vector<double>{0.1, 0.1}), 0.05605, 1e-4);
  // Fisher's exact test, the tea-tasting table [[3, 1], [1, 3]]: p = 17/70.
  EXPECT_NEAR(fisher_exact_greater(3, 1, 1, 3), 17.0 / 70.0, 1e-12);
  // Mann-Whitney normal approximation against the exact tail for 10 vs 10 disjoint samples.
  std::vector<double> a, b;
  for (int i = 0; i < 10; ++i) {
    a.push_back(10 + i);
    b.push_back(i);
  }
  EXPECT_LT(mann_whitney_p_greater(a, b), 1e-3);
  EXPECT_GT(mann_whitney_p_greater(b, a), 0.999);
  const auto ci = bootstrap_mean_interval(x, 0.95, 4999, 1);
  ASSERT_TRUE(ci);
  EXPECT_LT(ci->first, 3.0);
  EXPECT_GT(ci->second, 3.0);
  EXPECT_GE(ci->first, 1.0);
  EXPECT_LE(ci->second, 5.0);
  EXPECT_DOUBLE_EQ(permutation_p(std::vector<double>{0.0, 1.0, 2.0}, 1.0), 3.0 / 4.0);
}

}  // namespace test_pool
