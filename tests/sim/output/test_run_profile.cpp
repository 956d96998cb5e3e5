// The run profile's arithmetic on samples with known answers: each phase's wall time, speed,
// stage shares, contacts per particle and steps per rebuild; the sampling cadence; the round
// trip through a checkpoint's tags and a damaged one refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/output/run_profile.hpp"
#include "sim/schema/errors.hpp"

namespace jam {
namespace {

// A run of 1,000 steps sampled every 100: 200 particles for the first 500 steps (1 s of wall
// clock each 100 steps, 3 contacts per particle), then 100 particles (0.25 s per 100 steps,
// 1 contact per particle). Rebuilds every 50 steps, then every 25.
std::vector<ProfileSample> two_regimes() {
  std::vector<ProfileSample> s;
  ProfileSample x;
  for (int k = 0; k <= 10; ++k) {
    const bool late = k > 5;
    if (k > 0) {
      const double n = late ? 100.0 : 200.0;
      const double dw = late ? 0.25 : 1.0;
      x.wall += dw;
      x.particle_steps += 100.0 * n;
      x.rebuilds += late ? 4.0 : 2.0;
      x.neighbor += 0.1 * dw, x.pairs += 0.5 * dw, x.walls += 0.2 * dw, x.integrate += 0.1 * dw;
      x.particles = n;
      x.contacts = late ? 100.0 : 600.0;
      x.entries = 2.0 * x.contacts;
      x.removed = late ? 100.0 : 0.0;
    } else {
      x.particles = 200.0;
      x.contacts = 600.0;
    }
    x.step = 100 * k;
    x.time = 1e-6 * static_cast<double>(x.step);
    s.push_back(x);
  }
  return s;
}

TEST(RunProfile, EachPhaseGetsItsWallTimeSpeedSharesAndContacts) {
  const auto s = two_regimes();
  const auto c = phase_costs(s, {{"early", 0.0, 500e-6}, {"late", 500e-6, 1000e-6}});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].steps, 500);
  EXPECT_DOUBLE_EQ(c[0].wall, 5.0);
  EXPECT_DOUBLE_EQ(c[0].speed, 500.0 * 200.0 / 5.0);
  EXPECT_DOUBLE_EQ(c[0].mean_particles, 200.0);
  EXPECT_DOUBLE_EQ(c[0].contacts_per_particle, 3.0);
  EXPECT_DOUBLE_EQ(c[0].entries_per_particle, 6.0);
  EXPECT_DOUBLE_EQ(c[0].steps_per_rebuild, 50.0);
  EXPECT_NEAR(c[0].pairs, 0.5, 1e-12);
  EXPECT_NEAR(c[0].other, 0.1, 1e-12);
  EXPECT_EQ(c[1].steps, 500);
  EXPECT_DOUBLE_EQ(c[1].wall, 1.25);
  EXPECT_DOUBLE_EQ(c[1].speed, 500.0 * 100.0 / 1.25);
  EXPECT_DOUBLE_EQ(c[1].contacts_per_particle, 1.0);
  EXPECT_DOUBLE_EQ(c[1].steps_per_rebuild, 25.0);
  EXPECT_NEAR(c[1].neighbor, 0.1, 1e-12);
  EXPECT_NEAR(c[1].walls, 0.2, 1e-12);
  EXPECT_NEAR(c[1].integrate, 0.1, 1e-12);
  // Where 100 particles had left the box (counted from t0 on).
  EXPECT_DOUBLE_EQ(time_removed_reached(s, 0.0, 100.0), 600e-6);
  EXPECT_TRUE(std::isinf(time_removed_reached(s, 0.0, 101.0)));
  EXPECT_TRUE(std::isinf(time_removed_reached(s, 700e-6, 1.0)));  // all 100 had gone by then
}

TEST(RunProfile, APhaseBetweenSamplesEndsOnTheSampleBeforeIt) {
  const auto s = two_regimes();
  // 250e-6 lies between the samples at steps 200 and 300: the phase is cut at 200.
  const auto c = phase_costs(s, {{"a", 0.0, 250e-6}, {"b", 250e-6, 1000e-6}});
  EXPECT_EQ(c[0].steps, 200);
  EXPECT_EQ(c[1].steps, 800);
  EXPECT_DOUBLE_EQ(c[0].wall + c[1].wall, s.back().wall);
  // A phase of no samples' length costs nothing.
  const auto none = phase_costs(s, {{"empty", 310e-6, 350e-6}});
  EXPECT_EQ(none[0].steps, 0);
  EXPECT_EQ(none[0].wall, 0.0);
  EXPECT_EQ(none[0].other, 0.0);
}

// A spreading case's boundaries fall on the steps nearest the layout's times, also where that
// step lies just after the time (rounded up): each phase then has exactly its steps.
TEST(RunProfile, SpreadingPhasesMeetTheirBoundarySamplesExactly) {
  SpreadingLayout l{};
  l.lift_start_time = 0.05, l.motion_start_time = 0.055, l.constant_speed_time = 0.075, l.end_time = 0.1;
  const double dt = 3.16507e-7;
  const auto steps = spreading_phase_steps(l, dt);
  ASSERT_EQ(steps.size(), 3u);
  // 0.055 / dt = 173,771.6...: rounded up, so that step's time lies above 0.055.
  EXPECT_EQ(steps[1], 173772);
  EXPECT_GT(static_cast<double>(steps[1]) * dt, 0.055);
  const std::int64_t end_step = std::llround(l.end_time / dt);
  World w;
  w.dt = dt;
  w.p.x.resize(10);
  RunProfile p(3159, steps);
  p.start(0.0);
  p.sample(w, 0.0);
  for (std::int64_t k = 1; k <= end_step; ++k) {
    w.step = k;
    w.time = static_cast<double>(k) * dt;  // as advance counts it
    if (k == steps[2] + 20000) w.removed = 1;  // 1 of 10 gone during the spreading: the end begins
    p.after_step(w, 1e-6 * static_cast<double>(k));
  }
  p.finish(w, 1.0);
  const double end_time = static_cast<double>(end_step) * dt;
  const auto phases = spreading_phases(l, p.samples(), end_time, dt);
  ASSERT_EQ(phases.size(), 5u);
  const auto c = phase_costs(p.samples(), phases);
  EXPECT_EQ(c[0].steps, steps[0]);
  EXPECT_EQ(c[1].steps, steps[1] - steps[0]);
  EXPECT_EQ(c[2].steps, steps[2] - steps[1]);
  // The end starts at the first sample after the removal.
  const std::int64_t end_from = (steps[2] + 20000 + 3158) / 3159 * 3159;
  EXPECT_EQ(c[3].steps, end_from - steps[2]);
  EXPECT_EQ(c[4].steps, end_step - end_from);
  EXPECT_DOUBLE_EQ(c[4].t1, end_time);
  // finish() put the whole session's wall clock on the last sample.
  EXPECT_DOUBLE_EQ(p.samples().back().wall, 1.0);
  // No removal after the constant speed: no end phase.
  World quiet;
  quiet.dt = dt;
  quiet.p.x.resize(10);
  quiet.removed = 3;  // before the spreading: not the end
  RunProfile q(3159, steps);
  q.start(0.0);
  q.sample(quiet, 0.0);
  quiet.step = end_step;
  quiet.time = end_time;
  q.finish(quiet, 1.0);
  EXPECT_EQ(spreading_phases(l, q.samples(), end_time, dt).size(), 4u);
}

TEST(RunProfile, SamplesAtItsCadenceAndAtTheExtraStepsAndRoundTripsThroughTags) {
  World w;
  w.dt = 1e-6;
  w.p.x.resize(3);
  RunProfile p(10, {15, 3});
  p.start(0.0);
  p.sample(w, 0.0);
  for (int k = 1; k <= 30; ++k) {
    w.step = k;
    w.time = k * w.dt;
    p.after_step(w, 0.01 * k);
  }
  std::vector<std::int64_t> steps;
  for (const auto& x : p.samples()) steps.push_back(x.step);
  EXPECT_EQ(steps, (std::vector<std::int64_t>{0, 3, 10, 15, 20, 30}));
  EXPECT_DOUBLE_EQ(p.samples().back().particle_steps, 90.0);
  EXPECT_DOUBLE_EQ(p.samples().back().wall, 0.3);

  CheckpointTags tags;
  p.save(tags);
  RunProfile q(10, {15, 3});
  q.restore(tags, "x.checkpoint");
  ASSERT_EQ(q.samples().size(), p.samples().size());
  EXPECT_EQ(q.samples()[3].step, 15);
  // A resumed session's clock continues from the last sample.
  q.start(100.0);
  w.step = 40;
  q.after_step(w, 100.5);
  EXPECT_DOUBLE_EQ(q.samples().back().wall, 0.8);
  EXPECT_DOUBLE_EQ(q.samples().back().particle_steps, 93.0);

  CheckpointTags bad = tags;
  bad.reals["profile"].pop_back();
  RunProfile r(10, {});
  try {
    r.restore(bad, "x.checkpoint");
    FAIL() << "a damaged profile was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("x.checkpoint: /output_state/reals_profile"), std::string::npos);
  }
  CheckpointTags backwards = tags;
  std::swap(backwards.reals["profile"][0], backwards.reals["profile"][14]);  // two samples' steps
  EXPECT_THROW(r.restore(backwards, "x.checkpoint"), IoError);
}

}  // namespace
}  // namespace jam
