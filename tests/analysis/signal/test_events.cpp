// Jamming events on synthetic force signals with known answers, and the
// baseline / noise estimators they rest on. The signals vary seed, noise level,
// force scale and sampling interval while the detector runs on its defaults,
// to show that the defaults follow the data rather than one tuned signal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/signal/baseline.hpp"
#include "analysis/signal/events.hpp"

namespace test_events {

using namespace jam::signal;

// mt19937's output is fixed by the standard, normal_distribution's algorithm
// is not; drawing the Gaussian here keeps the signals identical everywhere.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : gen_(seed) {}
  double uniform() { return (static_cast<double>(gen_()) + 0.5) / 4294967296.0; }  // (0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double gauss() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  std::mt19937 gen_;
};

// ---------------------------------------------------------------- baseline

// Percentile of a window by sorting, NumPy's linear method.
double brute_percentile(std::vector<double> w, double q) {
  std::sort(w.begin(), w.end());
  const double pos = q / 100.0 * static_cast<double>(w.size() - 1);
  const auto k = static_cast<std::size_t>(pos);
  const double frac = pos - static_cast<double>(k);
  return k + 1 < w.size() ? w[k] + frac * (w[k + 1] - w[k]) : w[k];
}

std::vector<double> brute_rolling(const std::vector<double>& x, std::size_t window, double q,
                                  const std::vector<bool>& exclude = {}) {
  const std::size_t n = x.size(), h = window / 2;
  std::vector<double> out(n, std::nan(""));
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> w;
    for (std::size_t j = i > h ? i - h : 0; j <= std::min(n - 1, i + h); ++j) {
      if (exclude.empty() || !exclude[j]) w.push_back(x[j]);
    }
    if (!w.empty()) out[i] = brute_percentile(w, q);
  }
  return out;
}

std::vector<double> small_integers(std::size_t n, std::uint32_t seed) {
  Rng rng(seed);
  std::vector<double> x(n);
  for (double& v : x) v = std::floor(rng.uniform(0.0, 10.0));  // many ties
  return x;
}

TEST(RollingMedian, MatchesSortingWithTiesAndClippedEdges) {
  const auto x = small_integers(300, 11);
  for (std::size_t w : {1u, 3u, 7u, 51u, 301u, 999u}) {
    const auto got = rolling_median(x, w);
    const auto want = brute_rolling(x, w, 50.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_DOUBLE_EQ(got[i], want[i]) << "window " << w << " sample " << i;
    }
  }
  // At the edge the window is one-sided: sample 0 with window 5 sees x0..x2.
  EXPECT_DOUBLE_EQ(rolling_median({5, 1, 3, 9, 9}, 5)[0], 3.0);
  // Four samples (x0..x3) at index 1: mean of the middle two, (3 + 5) / 2.
  EXPECT_DOUBLE_EQ(rolling_median({5, 1, 3, 9, 9}, 5)[1], 4.0);
}

TEST(RollingPercentile, MatchesSorting) {
  Rng rng(12);
  std::vector<double> x(400);
  for (double& v : x) v = rng.gauss();
  for (double q : {0.0, 10.0, 37.5, 90.0, 100.0}) {
    const auto got = rolling_percentile(x, 41, q);
    const auto want = brute_rolling(x, 41, q);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_NEAR(got[i], want[i], 1e-12) << "q " << q << " sample " << i;
    }
  }
}

TEST(RollingMedian, ExcludedSamplesAndEmptyWindows) {
  const auto x = small_integers(300, 13);
  std::vector<bool> exclude(x.size(), false);
  for (std::size_t i = 100; i < 200; ++i) exclude[i] = true;
  for (std::size_t i = 250; i < 300; i += 3) exclude[i] = true;
  const std::size_t w = 21;
  const auto got = rolling_median(x, w, exclude);
  const auto want = brute_rolling(x, w, 50.0, exclude);
  // Windows centred on 110..189 (i - 10 >= 100, i + 10 <= 199) hold no usable
  // sample: linear between the results at 109 and 190.
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(want[i])) {
      const double a = want[109], b = want[190];
      const double s = static_cast<double>(i - 109) / (190.0 - 109.0);
      ASSERT_NEAR(got[i], a + s * (b - a), 1e-12) << i;
    } else {
      ASSERT_DOUBLE_EQ(got[i], want[i]) << i;
    }
  }
  EXPECT_TRUE(std::isnan(want[110]) && std::isnan(want[189]) && !std::isnan(want[109]) &&
              !std::isnan(want[190]));
}

TEST(RollingMedian, RejectsBadArguments) {
  const std::vector<double> x{1, 2, 3};
  EXPECT_THROW(rolling_median(x, 4), std::invalid_argument);
  EXPECT_THROW(rolling_median(x, 0), std::invalid_argument);
  EXPECT_THROW(rolling_median(x, 3, {true, false}), std::invalid_argument);
  EXPECT_THROW(rolling_median(x, 3, {true, true, true}), std::invalid_argument);
  EXPECT_THROW(rolling_percentile(x, 3, 101.0), std::invalid_argument);
}

TEST(RollingMedian, LongSignalMatchesSortingAtSpotChecks) {
  // 10^5 samples with a 1001-sample window: the size of a 10 s force signal at
  // 0.1 ms, which a sort per window would make far too slow.
  Rng rng(14);
  std::vector<double> x(100000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::sin(1e-4 * static_cast<double>(i)) + rng.gauss();
  const auto got = rolling_median(x, 1001);
  for (std::size_t i : {0u, 499u, 500u, 12345u, 99999u}) {
    const std::size_t a = i > 500 ? i - 500 : 0, b = std::min<std::size_t>(x.size() - 1, i + 500);
    std::vector<double> w(x.begin() + static_cast<std::ptrdiff_t>(a),
                          x.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    EXPECT_DOUBLE_EQ(got[i], brute_percentile(w, 50.0)) << i;
  }
}

TEST(Noise, MadSigmaIsGaussianSigmaAndIgnoresOutliers) {
  Rng rng(15);
  std::vector<double> v(20000);
  for (double& x : v) x = 3.0 + 2.0 * rng.gauss();
  EXPECT_NEAR(mad_sigma(v), 2.0, 0.06);
  // 10 % of samples replaced by huge spikes (events): the standard deviation
  // would be ~30; the MAD moves by ~15 % at most.
  for (std::size_t i = 0; i < v.size(); i += 10) v[i] = 100.0;
  EXPECT_NEAR(mad_sigma(v), 2.0, 0.3);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(Noise, ResidualAndDifferenceEstimatesUnderDrift) {
  // Drift of 50 sigma over the record: invisible to first differences, and
  // followed by a rolling median.
  Rng rng(16);
  const double sigma = 0.3;
  std::vector<double> x(20000);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(x.size());
    x[i] = 15.0 * s * s + 5.0 * std::sin(6.0 * s) + sigma * rng.gauss();
  }
  // The MAD of 2e4 (correlated) differences scatters by ~2 %.
  EXPECT_NEAR(noise_sigma_differences(x), sigma, 0.05 * sigma);
  EXPECT_NEAR(noise_sigma_residual(x, rolling_median(x, 201)), sigma, 0.05 * sigma);
}

// ----------------------------------------------------------------- signals

struct Planted {
  double t0, t1;  // [s] support of the added force
  JamClass cls;
};

struct Synthetic {
  std::vector<double> t, f;
  std::vector<Planted> jams;
};

struct Recipe {
  std::uint32_t seed = 1;
  double sigma = 0.01;    // [N] white noise
  double level = 2.0;     // [N] mean force without jams
  double dt = 1e-4;       // [s]
  double duration = 0.5;  // [s]
  double amp_min = 10.0;  // [sigma] jam amplitude range
  double amp_max = 40.0;
  bool plant = true;
};

// Baseline: level + a slow sine (period 0.8 s) + a linear drift, 3 and 4 sigma.
// Short jams: a raised-cosine pulse 0.5-2 ms long. Long jams: 8-30 ms with
// 0.5 ms linear rise and fall and a top that fluctuates by up to +-25 %
// (two sines, the faster one ~0.7 ms), like the rolling particle of the
// paper's long jam. Jams are 20-50 ms apart, 30 % of them long.
Synthetic make_signal(const Recipe& r) {
  Rng rng(r.seed);
  Synthetic s;
  const auto n = static_cast<std::size_t>(std::llround(r.duration / r.dt)) + 1;
  s.t.resize(n);
  s.f.resize(n);
  const double phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * r.dt;
    s.t[i] = t;
    s.f[i] = r.level + 3.0 * r.sigma * std::sin(2.0 * std::numbers::pi * t / 0.8 + phase) +
             4.0 * r.sigma * t / r.duration + r.sigma * rng.gauss();
  }
  if (!r.plant) return s;

  const auto add = [&](double t0, double t1, auto shape) {
    const auto i0 = static_cast<std::size_t>(std::ceil(t0 / r.dt));
    for (std::size_t i = i0; i < n && s.t[i] <= t1; ++i) s.f[i] += shape(s.t[i] - t0);
  };
  double t = 0.03 + rng.uniform(0.0, 0.01);
  while (true) {
    const bool is_long = rng.uniform() < 0.3;
    const double d = is_long ? rng.uniform(8e-3, 30e-3) : rng.uniform(0.5e-3, 2e-3);
    if (t + d > r.duration - 0.03) break;
    const double a = rng.uniform(r.amp_min, r.amp_max) * r.sigma;
    if (is_long) {
      const double p1 = rng.uniform(1.5e-3, 4e-3), p2 = rng.uniform(0.5e-3, 0.9e-3);
      const double ph = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const double ramp = 0.5e-3;
      add(t, t + d, [=](double u) {
        const double env = std::min({1.0, u / ramp, (d - u) / ramp});
        const double wobble = 0.15 * std::sin(2.0 * std::numbers::pi * u / p1 + ph) +
                              0.10 * std::sin(2.0 * std::numbers::pi * u / p2);
        return a * std::max(0.0, env) * (1.0 + wobble);
      });
    } else {
      add(t, t + d, [=](double u) {
        const double s1 = std::sin(std::numbers::pi * u / d);
        return a * s1 * s1;
      });
    }
    s.jams.push_back({t, t + d, is_long ? JamClass::long_jam : JamClass::short_jam});
    t += d + rng.uniform(0.02, 0.05);
  }
  return s;
}

std::string describe(const Recipe& r) {
  return "seed " + std::to_string(r.seed) + " sigma " + std::to_string(r.sigma) + " level " +
         std::to_string(r.level) + " dt " + std::to_string(r.dt);
}

// Edge error budget: a raised-cosine pulse of amplitude A >= 10 sigma crosses
// the 2 sigma edge level at asin(sqrt(0.2)) / pi = 0.148 of its length from
// either end, <= 0.3 ms for a 2 ms pulse; noise near the crossing adds about
// one sample. Long jams' 0.5 ms ramps put the crossing within 0.15 ms.
constexpr double k_edge_tolerance = 0.5e-3;  // [s]

void expect_found(const Recipe& recipe) {
  SCOPED_TRACE(describe(recipe));
  const Synthetic s = make_signal(recipe);
  const JamEvents found = find_jam_events(s.t, s.f);
  ASSERT_GE(s.jams.size(), 5u);

  EXPECT_EQ(found.events.size(), s.jams.size());
  for (const Planted& p : s.jams) {
    std::vector<const JamEvent*> overlapping;
    for (const JamEvent& e : found.events) {
      if (e.t_end >= p.t0 && e.t_start <= p.t1) overlapping.push_back(&e);
    }
    ASSERT_EQ(overlapping.size(), 1u) << "planted at " << p.t0;
    const JamEvent& e = *overlapping.front();
    EXPECT_NEAR(e.t_start, p.t0, k_edge_tolerance) << "planted at " << p.t0;
    EXPECT_NEAR(e.t_end, p.t1, k_edge_tolerance) << "planted at " << p.t0;
    EXPECT_EQ(e.jam_class, p.cls) << "planted at " << p.t0 << ", " << (p.t1 - p.t0) * 1e3 << " ms";
    EXPECT_GE(e.t_peak, e.t_start);
    EXPECT_LE(e.t_peak, e.t_end);
    EXPECT_GT(e.impulse, 0.0);
  }
  // The noise estimate is the planted sigma, not inflated by the jams.
  EXPECT_NEAR(found.settings.noise, recipe.sigma, 0.1 * recipe.sigma);
}

TEST(JamEvents, PlantedJamsAcrossSeedsNoiseLevelsAndSampling) {
  std::vector<Recipe> recipes;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    recipes.push_back({.seed = seed, .sigma = 0.01, .level = 2.0, .dt = 1e-4});
    recipes.push_back({.seed = 100 + seed, .sigma = 0.5, .level = 40.0, .dt = 1e-4});
    // Force fluctuating around zero, sampled twice as fast.
    recipes.push_back({.seed = 200 + seed, .sigma = 0.05, .level = 0.0, .dt = 5e-5});
    // Noisy, coarsely sampled, weaker jams.
    recipes.push_back({.seed = 300 + seed,
                       .sigma = 2.0,
                       .level = 100.0,
                       .dt = 2e-4,
                       .amp_min = 8.0,
                       .amp_max = 20.0});
  }
  std::size_t shorts = 0, longs = 0;
  for (const Recipe& r : recipes) {
    expect_found(r);
    for (const Planted& p : make_signal(r).jams) (p.cls == JamClass::long_jam ? longs : shorts)++;
  }
  // The recipes exercise both classes.
  EXPECT_GT(shorts, 20u);
  EXPECT_GT(longs, 10u);
}

TEST(JamEvents, PureNoiseGivesNoEvents) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    for (const Recipe base :
         {Recipe{.sigma = 0.01, .level = 2.0}, Recipe{.sigma = 3.0, .level = -50.0, .dt = 5e-5}}) {
      Recipe r = base;
      r.seed = 1000 + seed;
      r.plant = false;
      SCOPED_TRACE(describe(r));
      const Synthetic s = make_signal(r);
      const JamEvents found = find_jam_events(s.t, s.f);
      EXPECT_TRUE(found.events.empty());
      EXPECT_FALSE(found.settings.baseline_refined);
      EXPECT_NEAR(found.settings.noise, r.sigma, 0.1 * r.sigma);
    }
  }
}

// A quiet signal (sigma 0.01 N on 2 N) with jams written in by hand.
struct Quiet {
  std::vector<double> t, f;
  explicit Quiet(std::uint32_t seed, double duration = 0.5, double dt = 1e-4) {
    Rng rng(seed);
    const auto n = static_cast<std::size_t>(std::llround(duration / dt)) + 1;
    for (std::size_t i = 0; i < n; ++i) {
      t.push_back(static_cast<double>(i) * dt);
      f.push_back(2.0 + 0.01 * rng.gauss());
    }
  }
  // Adds `shape(u)` for u = t - t0 in [0, t1 - t0].
  template <class Shape>
  void add(double t0, double t1, Shape shape) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= t0 && t[i] <= t1) f[i] += shape(t[i] - t0);
    }
  }
  void add_flat(double t0, double t1, double a) {
    add(t0, t1, [=](double) { return a; });
  }
};

TEST(JamEvents, PaperLikeLongAndShortJam) {
  // The long jam of Fig. 6 at 2.0 D90, 0.3025-0.3135 s, and a short one at
  // 0.325 s. The step raises samples 3025..3135 (bounds half a sample out, so
  // rounding of t cannot move them).
  Quiet q(21);
  q.add_flat(0.30245, 0.31355, 0.3);
  q.add(0.3245, 0.3255, [](double u) { return 0.5 * std::sin(std::numbers::pi * u / 1e-3); });
  const JamEvents found = find_jam_events(q.t, q.f);
  ASSERT_EQ(found.events.size(), 2u);
  const JamEvent& lj = found.events[0];
  EXPECT_EQ(lj.jam_class, JamClass::long_jam);
  EXPECT_EQ(to_string(lj.jam_class), "long");
  // A step rise: the 2 sigma crossing lies 0.02 / 0.3 of a sample after the
  // last low sample, 0.93 dt before the first raised one.
  EXPECT_NEAR(lj.t_start, 0.3025, 1e-4);
  EXPECT_NEAR(lj.t_end, 0.3135, 1e-4);
  EXPECT_NEAR(lj.duration, 0.011, 2e-4);
  // Trapezoid: 110 intervals at 0.3 N plus two crossing segments of 0.93 dt
  // at a mean (0.02 + 0.3) / 2 N, i.e. 0.3 N * (110 + 0.995) dt: the step's
  // 111 samples. Noise adds 0.01 N * sqrt(111) * dt = 1.05e-5 N s (one
  // sigma; this seed draws +2.9 sigma), so allow 4 sigma.
  EXPECT_NEAR(lj.impulse, 0.3 * 111 * 1e-4, 4.5e-5);
  EXPECT_NEAR(lj.peak_force, 2.3, 0.05);
  EXPECT_NEAR(lj.prominence, 0.3, 0.05);
  const JamEvent& sj = found.events[1];
  EXPECT_EQ(sj.jam_class, JamClass::short_jam);
  EXPECT_EQ(to_string(sj.jam_class), "short");
  EXPECT_NEAR(sj.t_peak, 0.325, 1e-4);
  EXPECT_EQ(found.count(JamClass::long_jam), 1u);
  EXPECT_EQ(found.count(JamClass::short_jam), 1u);
}

TEST(JamEvents, SettingsAreEchoed) {
  Quiet q(22);
  q.add_flat(0.2, 0.21, 0.3);
  const JamEvents found = find_jam_events(q.t, q.f);
  ASSERT_EQ(found.events.size(), 1u);
  const JamEventSettings& s = found.settings;
  EXPECT_NEAR(s.dt, 1e-4, 1e-12);
  EXPECT_EQ(s.baseline_window, 1001u);  // 0.1 s / 0.1 ms = 1000, made odd
  EXPECT_DOUBLE_EQ(s.merge_gap, 1e-3);  // max(1 ms, 3 samples)
  EXPECT_DOUBLE_EQ(s.long_min_duration, 5e-3);
  EXPECT_TRUE(s.baseline_refined);
  EXPECT_DOUBLE_EQ(s.min_height, 5.0 * s.noise);
  EXPECT_DOUBLE_EQ(s.min_prominence, 5.0 * s.noise);
  EXPECT_DOUBLE_EQ(s.edge_threshold, 2.0 * s.noise);
  ASSERT_EQ(found.baseline.size(), q.f.size());
  EXPECT_NEAR(found.baseline[q.f.size() / 2], 2.0, 0.005);
  // The refined baseline ignores the jam: flat under it too.
  EXPECT_NEAR(found.baseline[2050], 2.0, 0.005);
}

TEST(JamEvents, FluctuationsInsideOneJamMergeAndSeparateJamsDoNot) {
  Quiet q(23);
  // A long jam that collapses to the baseline for 0.5 ms in the middle.
  q.add_flat(0.09995, 0.10605, 0.3);   // samples 1000..1060
  q.add_flat(0.10645, 0.11505, 0.25);  // samples 1065..1150
  // Two short jams whose spans are 3 ms apart.
  const auto pulse = [](double u) { return 0.4 * std::sin(std::numbers::pi * u / 1e-3); };
  q.add(0.200, 0.201, pulse);
  q.add(0.204, 0.205, pulse);
  const JamEvents found = find_jam_events(q.t, q.f);
  ASSERT_EQ(found.events.size(), 3u);
  EXPECT_EQ(found.events[0].jam_class, JamClass::long_jam);
  EXPECT_GE(found.events[0].peak_count, 2u);
  EXPECT_NEAR(found.events[0].t_start, 0.100, 1e-4);
  EXPECT_NEAR(found.events[0].t_end, 0.115, 1e-4);
  EXPECT_EQ(found.events[1].jam_class, JamClass::short_jam);
  EXPECT_EQ(found.events[2].jam_class, JamClass::short_jam);

  // A merge gap wider than the 3 ms pause makes the two short jams one event.
  JamEventParams wide;
  wide.merge_gap = 5e-3;
  EXPECT_EQ(find_jam_events(q.t, q.f, wide).events.size(), 2u);
}

TEST(JamEvents, OverridesReplaceTheDefaults) {
  Quiet q(24);
  q.add_flat(0.30245, 0.31355, 0.3);
  JamEventParams p;
  p.long_min_duration = 0.02;  // 11 ms is now short
  auto found = find_jam_events(q.t, q.f, p);
  ASSERT_EQ(found.events.size(), 1u);
  EXPECT_EQ(found.events[0].jam_class, JamClass::short_jam);

  p = {};
  p.min_height = 0.5;  // [N] above the 0.3 N jam
  EXPECT_TRUE(find_jam_events(q.t, q.f, p).events.empty());

  p = {};
  p.noise = 0.1;  // [N] claimed noise: 5 sigma = 0.5 N, again above the jam
  found = find_jam_events(q.t, q.f, p);
  EXPECT_TRUE(found.events.empty());
  EXPECT_DOUBLE_EQ(found.settings.noise, 0.1);

  p = {};
  p.noise_estimate = NoiseEstimate::difference_mad;
  p.baseline_span = 0.05;
  found = find_jam_events(q.t, q.f, p);
  ASSERT_EQ(found.events.size(), 1u);
  EXPECT_EQ(found.settings.baseline_window, 501u);
  EXPECT_NEAR(found.settings.noise, 0.01, 0.001);
}

TEST(JamEvents, ShortPulseImpulse) {
  // Raised cosine, A = 1 N (100 sigma), D = 2 ms: area A * D / 2 = 1e-3 N s.
  // The tails below the 2 sigma edge, u = asin(sqrt(0.02)) / pi = 4.5 % of the
  // length at each end, hold A * D * (u/2 - sin(2 pi u) / (4 pi)) = 5e-7 N s
  // each; the noise integral is ~ sigma * sqrt(20) * dt = 5e-6 N s.
  Quiet q(25);
  q.add(0.25, 0.252, [](double u) {
    const double s = std::sin(std::numbers::pi * u / 2e-3);
    return s * s;
  });
  const JamEvents found = find_jam_events(q.t, q.f);
  ASSERT_EQ(found.events.size(), 1u);
  EXPECT_NEAR(found.events[0].impulse, 1e-3, 2e-5);
  EXPECT_NEAR(found.events[0].t_peak, 0.251, 1e-4);
  EXPECT_NEAR(found.events[0].excess_force, 1.0, 0.03);
}

TEST(JamEvents, RejectsBadInput) {
  EXPECT_THROW(find_jam_events({0.0, 1.0, 1.0}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(find_jam_events({0.0, 1.0}, {1, 2, 3}), std::invalid_argument);
  JamEventParams p;
  p.baseline_span = 0.0;
  EXPECT_THROW(find_jam_events({0.0, 1.0, 2.0}, {1, 2, 3}, p), std::invalid_argument);
  // Too short for any peak: nothing found, no throw.
  EXPECT_TRUE(find_jam_events({0.0, 1.0}, {1, 2}).events.empty());
}

}  // namespace test_events
