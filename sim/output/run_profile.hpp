#pragma once
// Where a run spends its time, over its whole simulated time: the wall clock, the particles,
// contacts and list entries, the rebuilds and the solver's stage timers sampled at fixed
// steps, then summed per phase of the run (for a spreading case: settling, lift,
// acceleration, spreading, the end). A benchmark on a settled bed cannot say which stage a
// real case is short of; this can, for every run, at a cost of one pass over the list per
// sample. The samples go into every checkpoint, so a resumed run's profile covers the whole
// run, sessions before the resume included.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/core/world.hpp"
#include "sim/output/checkpoint.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam {

// The run at one step: counters and timers since the start (wall clock summed over the
// sessions up to their last checkpoint), the counts of particles, contacts and entries now.
struct ProfileSample {
  std::int64_t step = 0;
  double time = 0.0;         // [s] simulated
  double wall = 0.0;         // [s] since the run started
  double particles = 0.0;    // in the box
  double removed = 0.0;      // left the box so far
  double contacts = 0.0;     // touching particle pairs (half the mean coordination number times particles)
  double wall_contacts = 0.0;  // touching particle-wall and particle-cap pairs
  double entries = 0.0;      // neighbour-list entries
  double rebuilds = 0.0;     // since the start
  double neighbor = 0.0, pairs = 0.0, walls = 0.0, integrate = 0.0;  // stage timers [s]
  double particle_steps = 0.0;  // since the start
};

// A stretch of simulated time with a name; phases are contiguous and in order.
struct ProfilePhase {
  std::string name;
  double t0 = 0.0, t1 = 0.0;  // [s]
};

// One phase's cost, from the samples at its ends (and the samples inside for the means).
struct PhaseCost {
  std::string name;
  double t0 = 0.0, t1 = 0.0;  // [s] simulated, as sampled
  std::int64_t steps = 0;
  double wall = 0.0;            // [s]
  double particle_steps = 0.0;
  double speed = 0.0;           // particle-steps per wall second
  double mean_particles = 0.0;  // step-weighted over the phase's samples
  double contacts_per_particle = 0.0, wall_contacts_per_particle = 0.0, entries_per_particle = 0.0;
  double rebuilds = 0.0;
  double steps_per_rebuild = 0.0;  // 0 when the phase had none
  // Shares of the phase's wall time; `other` is the rest (outputs, checkpoints, the loop).
  double neighbor = 0.0, pairs = 0.0, walls = 0.0, integrate = 0.0, other = 0.0;
};

// Samples every `every` steps, at every step in `extra` (phase boundaries) and whenever
// asked (every checkpoint, the end).
class RunProfile {
 public:
  RunProfile(std::int64_t every, std::vector<std::int64_t> extra);
  // This session's wall clock starts now; a resumed run continues the restored samples' clock.
  void start(double wall_now);
  // After every step: counts its particle-steps and samples when the step is due.
  void after_step(const World& world, double wall_now);
  void sample(const World& world, double wall_now);
  // The last sample: the run's end, with everything up to `wall_now` (the final checkpoint and
  // flush) in its wall clock even when a checkpoint sampled the same step.
  void finish(const World& world, double wall_now);
  // Into / out of a checkpoint's tags ("profile"); restore throws IoError naming `file` when
  // the stored samples are damaged.
  void save(CheckpointTags& tags) const;
  void restore(const CheckpointTags& tags, const std::string& file);
  const std::vector<ProfileSample>& samples() const { return samples_; }

 private:
  std::int64_t every_;
  std::vector<std::int64_t> extra_;  // sorted
  double wall_offset_ = 0.0, session_start_ = 0.0, particle_steps_ = 0.0;
  std::vector<ProfileSample> samples_;
};

// The world's counts and timers now, at `wall` seconds into the run.
ProfileSample profile_sample(const World& world, double wall, double particle_steps);

// The time of the first sample at or after t0 by which at least `count` more particles had left
// the box than at t0 (infinity when none): where a heap pushed off the far end starts to cost
// differently.
double time_removed_reached(const std::vector<ProfileSample>& samples, double t0, double count);

// A spreading case's phases: settle, lift, accelerate, spread and, once 1 % of the particles
// have left the box after the constant speed is reached, the end. Each boundary is the time of
// the step it falls on (step * dt, as the world counts it), so it meets its sample exactly.
std::vector<ProfilePhase> spreading_phases(const SpreadingLayout& layout, const std::vector<ProfileSample>& samples,
                                           double end_time, double dt);
// The steps of those boundaries, to sample there.
std::vector<std::int64_t> spreading_phase_steps(const SpreadingLayout& layout, double dt);

// Each phase's cost. A phase whose ends fall on the same sample has zero steps.
std::vector<PhaseCost> phase_costs(const std::vector<ProfileSample>& samples, const std::vector<ProfilePhase>& phases);

// The time series (one row per sample, SI units) and the phases as JSON
// ("jamscope.profile/1", with the step the samples start from: above 0 when the run was
// resumed from a checkpoint written before profiles); both written atomically, IoError naming
// the file.
void write_profile_csv(const std::string& path, const std::vector<ProfileSample>& samples);
void write_profile_json(const std::string& path, const std::vector<PhaseCost>& phases,
                        const std::vector<ProfileSample>& samples);

// The phase table as terminal text.
std::string phase_table(const std::vector<PhaseCost>& phases);

}  // namespace jam
