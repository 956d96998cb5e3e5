// The online trigger of jam-triggered capture (capture_trigger.hpp) on signals with known
// answers: planted pulses 20 noise levels high start a capture at their first sample, hold
// it to their end and add `post` after; frequent 6-sigma pulses are all caught, their samples
// kept out of the noise; a lasting rise ends its capture; Gaussian noise alone never starts
// one; a state saved and restored continues bit for bit; bad settings are named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sim/output/capture_trigger.hpp"

namespace test_capture_trigger {

using jam::CaptureSettings;
using jam::CaptureTrigger;
using Phase = CaptureTrigger::Phase;

CaptureSettings settings() {
  CaptureSettings s;
  s.interval = 1e-4;
  s.baseline_span = 0.1;  // 1000 samples
  s.post = 0.5e-3;        // 5 samples
  return s;
}

// 1 s at 0.1 ms: a load of 1 mN with 10 uN of noise, and pulses of 200 uN for 2 ms.
std::vector<double> signal(const std::vector<double>& pulse_starts, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-5);
  std::vector<double> f(10000);
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double t = 1e-4 * static_cast<double>(k);
    f[k] = 1e-3 + noise(rng);
    for (double t0 : pulse_starts)
      if (t >= t0 - 1e-9 && t < t0 + 2e-3 - 1e-9) f[k] += 2e-4;
  }
  return f;
}

TEST(CaptureTrigger, PlantedPulsesStartAndEndCaptures) {
  const std::vector<double> starts{0.3, 0.5, 0.7};
  const std::vector<double> f = signal(starts, 1);
  CaptureTrigger trig(settings());
  std::vector<Phase> phase;
  std::vector<std::size_t> started;
  for (std::size_t k = 0; k < f.size(); ++k) {
    phase.push_back(trig.feed(f[k]));
    if (trig.started()) started.push_back(k);
  }
  ASSERT_EQ(started.size(), 3u);
  EXPECT_EQ(trig.captures(), 3);
  for (std::size_t p = 0; p < 3; ++p) {
    const auto k0 = static_cast<std::size_t>(std::lround(starts[p] / 1e-4));
    EXPECT_EQ(started[p], k0);  // the pulse's first sample
    for (std::size_t k = k0; k < k0 + 20; ++k) EXPECT_EQ(phase[k], Phase::active) << "sample " << k;
    for (std::size_t k = k0 + 20; k < k0 + 25; ++k) EXPECT_EQ(phase[k], Phase::post) << "sample " << k;
    EXPECT_EQ(phase[k0 + 25], Phase::idle);
  }
  // The noise estimate is the planted 10 uN within 10 %, the baseline the 1 mN load.
  EXPECT_NEAR(trig.noise(), 1e-5, 1e-6);
  EXPECT_NEAR(trig.baseline(), 1e-3, 2e-6);
}

TEST(CaptureTrigger, FrequentJamsStayOutOfTheNoise) {
  // Pulses of 6 noise levels for 2 ms every 6 ms from 0.2 s on: a third of the samples. Were
  // they in the windows, the residuals' MAD would read some 1.8 noise levels and the 5-sigma
  // threshold stand at about 9: no pulse would start a capture. Kept out, every one does.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1e-5);
  std::vector<double> f(10000);
  std::vector<std::size_t> starts;
  for (std::size_t k = 0; k < f.size(); ++k) {
    f[k] = 1e-3 + noise(rng);
    if (k >= 2000 && k < 9000 && (k - 2000) % 60 < 20) f[k] += 6e-5;
    if (k >= 2000 && k < 9000 && (k - 2000) % 60 == 0) starts.push_back(k);
  }
  CaptureTrigger trig(settings());
  std::vector<std::size_t> started;
  for (std::size_t k = 0; k < f.size(); ++k) {
    trig.feed(f[k]);
    if (trig.started()) started.push_back(k);
  }
  std::size_t caught = 0;
  for (std::size_t k0 : starts)
    caught += std::count_if(started.begin(), started.end(), [&](std::size_t k) { return k >= k0 && k < k0 + 20; }) > 0;
  EXPECT_EQ(caught, starts.size());
  EXPECT_LE(started.size(), starts.size() + 2);  // and hardly any capture of noise
  EXPECT_NEAR(trig.noise(), 1e-5, 1.5e-6);
}

TEST(CaptureTrigger, ALastingRiseBecomesTheBaseline) {
  // The load steps up by 20 noise levels at 0.5 s and stays: one capture, which ends once
  // the held-out quarter window is over and the median has followed (within 0.1 s).
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 1e-5);
  CaptureTrigger trig(settings());
  std::size_t last_active = 0;
  for (std::size_t k = 0; k < 10000; ++k) {
    const Phase p = trig.feed(1e-3 + (k >= 5000 ? 2e-4 : 0.0) + noise(rng));
    if (p != Phase::idle) last_active = k;
  }
  EXPECT_EQ(trig.captures(), 1);
  EXPECT_GT(last_active, 5000u + 250u);
  EXPECT_LT(last_active, 6000u);
  EXPECT_NEAR(trig.baseline(), 1.2e-3, 5e-6);
}

TEST(CaptureTrigger, ARestoreInsideALongCaptureKeepsItsHeldOutCount) {
  // Stopped 200 samples into the lasting rise's capture, 51 short of the quarter window: a
  // restored trigger that lost the count would hold the next 250 samples out, not 51.
  std::mt19937_64 rng(13);
  std::normal_distribution<double> noise(0.0, 1e-5);
  std::vector<double> f(8000);
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = 1e-3 + (k >= 5000 ? 2e-4 : 0.0) + noise(rng);
  CaptureTrigger whole(settings()), first(settings());
  std::vector<Phase> a, b;
  std::vector<double> ba, bb;
  for (double v : f) a.push_back(whole.feed(v)), ba.push_back(whole.baseline());
  for (std::size_t k = 0; k < 5200; ++k) b.push_back(first.feed(f[k])), bb.push_back(first.baseline());
  CaptureTrigger second(settings());
  second.restore(first.state_reals(), first.state_ints());
  for (std::size_t k = 5200; k < f.size(); ++k) b.push_back(second.feed(f[k])), bb.push_back(second.baseline());
  EXPECT_EQ(a, b);
  EXPECT_EQ(ba, bb);
  // The same state without its last integer (a checkpoint from before the count) restores
  // with a count of 0: its baseline starts to follow 200 samples early.
  std::vector<std::int64_t> seven = first.state_ints();
  ASSERT_EQ(seven.size(), 8u);
  EXPECT_EQ(seven[7], 199);  // the capture's first sample entered the windows
  seven.pop_back();
  CaptureTrigger old(settings());
  old.restore(first.state_reals(), seven);
  std::vector<double> bo;
  for (std::size_t k = 5200; k < 5460; ++k) old.feed(f[k]), bo.push_back(old.baseline());
  EXPECT_EQ(bo[10], bb[5210]);   // still held out: the frozen baseline
  EXPECT_NE(bo[255], bb[5455]);  // held out longer than the whole trigger's 50 samples
  std::vector<std::int64_t> bad = first.state_ints();
  bad[7] = -1;
  EXPECT_THROW(old.restore(first.state_reals(), bad), std::invalid_argument);
}

TEST(CaptureTrigger, NoiseAloneStartsNothingAndTheWarmUpWaits) {
  for (unsigned seed : {2u, 3u, 4u}) {
    const std::vector<double> f = signal({}, seed);
    CaptureTrigger trig(settings());
    for (double v : f) trig.feed(v);
    EXPECT_EQ(trig.captures(), 0) << "seed " << seed;
  }
  // A pulse within the first quarter of the window comes before the median can be trusted.
  const std::vector<double> f = signal({0.01}, 5);
  CaptureTrigger trig(settings());
  for (std::size_t k = 0; k < 300; ++k) trig.feed(f[k]);
  EXPECT_EQ(trig.captures(), 0);
}

TEST(CaptureTrigger, ARestoredStateContinuesBitForBit) {
  const std::vector<double> f = signal({0.3, 0.31, 0.6}, 6);
  CaptureTrigger whole(settings()), first(settings());
  std::vector<Phase> a, b;
  for (std::size_t k = 0; k < f.size(); ++k) a.push_back(whole.feed(f[k]));
  for (std::size_t k = 0; k < 3005; ++k) b.push_back(first.feed(f[k]));  // stops inside the first pulse
  CaptureTrigger second(settings());
  second.restore(first.state_reals(), first.state_ints());
  for (std::size_t k = 3005; k < f.size(); ++k) b.push_back(second.feed(f[k]));
  EXPECT_EQ(a, b);
  EXPECT_EQ(whole.captures(), second.captures());
  EXPECT_EQ(whole.baseline(), second.baseline());
  EXPECT_EQ(whole.noise(), second.noise());
  EXPECT_THROW(second.restore({1.0}, {1, 2}), std::invalid_argument);
  std::vector<std::int64_t> ints = first.state_ints();
  ints[3] = -1;  // a negative count of post samples left (a damaged checkpoint)
  EXPECT_THROW(second.restore(first.state_reals(), ints), std::invalid_argument);
}

TEST(CaptureTrigger, ASampleThatIsNotFiniteIsNoSample) {
  // b gets a NaN before every sample of a's signal: the NaN leaves its phase as it was, and
  // b stays in step with a throughout, the planted pulse included.
  const std::vector<double> f = signal({0.3}, 7);
  CaptureTrigger a(settings()), b(settings());
  Phase last = Phase::idle;
  for (double v : f) {
    EXPECT_EQ(b.feed(std::nan("")), last);
    EXPECT_FALSE(b.started());
    last = a.feed(v);
    EXPECT_EQ(b.feed(v), last);
  }
  EXPECT_EQ(a.captures(), 1);
  EXPECT_EQ(b.captures(), 1);
  EXPECT_EQ(a.baseline(), b.baseline());
  EXPECT_EQ(a.noise(), b.noise());
}

TEST(CaptureTrigger, BadSettingsAreNamed) {
  EXPECT_TRUE(jam::check_capture_settings(CaptureSettings{}).empty());  // off
  CaptureSettings s = settings();
  EXPECT_TRUE(jam::check_capture_settings(s).empty());
  s.off_sigmas = 6.0;
  ASSERT_FALSE(jam::check_capture_settings(s).empty());
  EXPECT_EQ(jam::check_capture_settings(s).front().rfind("capture_off_sigmas", 0), 0u);
  s = settings();
  s.baseline_span = 5e-4;
  EXPECT_EQ(jam::check_capture_settings(s).front().rfind("capture_baseline_span", 0), 0u);
  s = settings();
  s.interval = -1.0;
  EXPECT_EQ(jam::check_capture_settings(s).front().rfind("capture_interval", 0), 0u);
  EXPECT_THROW(CaptureTrigger(CaptureSettings{}), std::invalid_argument);
}

}  // namespace test_capture_trigger
