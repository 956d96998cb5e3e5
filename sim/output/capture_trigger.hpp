#pragma once
// When to capture contact frames densely: an online version of the jam detector's threshold
// (analysis/jamming), fed the base force every capture interval while the run goes.
//
// The baseline is the median of the last `baseline_span` of samples (the detector's rolling
// median, made causal), the noise 1.4826 x the median absolute residual over the same
// samples (the detector's residual MAD). A capture starts when the force rises above the
// baseline by `sigmas` noise levels (the detector's height_sigmas) and holds until it falls
// below `off_sigmas` (its edge_sigmas); `post` more time is kept after the fall. The samples
// of a capture stay out of the windows, up to a quarter of the window (the detector's second
// pass, which leaves its events out of the baseline and the noise). Until a quarter of the
// window is filled the trigger stays idle: too few samples for a median.
//
// The state is plain numbers, so a checkpoint can store it and a resumed run continue it
// bit for bit.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "sim/scene/capture_settings.hpp"

namespace jam {

class CaptureTrigger {
 public:
  enum class Phase : std::int32_t { idle = 0, active = 1, post = 2 };

  CaptureTrigger() = default;
  explicit CaptureTrigger(const CaptureSettings& s);

  // Feeds one sample; returns the phase the sample falls in. `started()` is true when this
  // sample began a capture (idle -> active).
  Phase feed(double force);
  bool started() const { return started_; }
  double baseline() const { return baseline_; }
  double noise() const { return noise_; }
  std::int64_t captures() const { return captures_; }  // captures begun so far

  // The whole state as numbers, and back (a checkpoint's arrays).
  std::vector<double> state_reals() const;
  std::vector<std::int64_t> state_ints() const;
  void restore(const std::vector<double>& reals, const std::vector<std::int64_t>& ints);

 private:
  std::size_t window_ = 1, post_samples_ = 0;
  double sigmas_ = 5.0, off_sigmas_ = 2.0;
  std::deque<double> forces_, residuals_;          // in arrival order
  std::vector<double> sorted_forces_, sorted_abs_;  // the same, sorted
  Phase phase_ = Phase::idle;
  std::size_t post_left_ = 0;
  std::size_t held_ = 0;  // samples of the current capture kept out of the windows
  bool started_ = false;
  double baseline_ = 0.0, noise_ = 0.0;
  std::int64_t captures_ = 0;
};

}  // namespace jam
