#include "sim/output/capture_trigger.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace jam {

namespace {

double median(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  if (n == 0) return 0.0;
  return n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

// Adds v to the window (arrival order and sorted), dropping the oldest past `window`.
void push(std::deque<double>& order, std::vector<double>& sorted, double v, std::size_t window) {
  order.push_back(v);
  sorted.insert(std::upper_bound(sorted.begin(), sorted.end(), v), v);
  if (order.size() <= window) return;
  const double old = order.front();
  order.pop_front();
  sorted.erase(std::lower_bound(sorted.begin(), sorted.end(), old));
}

}  // namespace

CaptureTrigger::CaptureTrigger(const CaptureSettings& s) : sigmas_(s.sigmas), off_sigmas_(s.off_sigmas) {
  // Checked before any division by the interval.
  if (!s.enabled() || !std::isfinite(s.interval)) throw std::invalid_argument("CaptureTrigger: capture is off (interval 0)");
  window_ = static_cast<std::size_t>(std::max(8.0, std::round(s.baseline_span / s.interval)));
  post_samples_ = static_cast<std::size_t>(std::max(0.0, std::round(s.post / s.interval)));
}

CaptureTrigger::Phase CaptureTrigger::feed(double force) {
  started_ = false;
  // A force that is not finite (a run that diverged) would break the sorted windows: it is
  // not a sample, and the phase stays as it was.
  if (!std::isfinite(force)) return phase_;
  // The detector's second pass leaves its events out of the baseline and the noise: here the
  // samples of a capture stay out of the windows, for at most a quarter of the window (a
  // capture that long is a new level, which the baseline has to follow). Frequent jams
  // would otherwise lift the noise over the window and hide the next one.
  const bool held_out = phase_ != Phase::idle && held_ < window_ / 4;
  double r = force - baseline_;
  if (held_out) {
    ++held_;
  } else {
    push(forces_, sorted_forces_, force, window_);
    baseline_ = median(sorted_forces_);
    r = force - baseline_;
    push(residuals_, sorted_abs_, std::abs(r), window_);
    noise_ = 1.4826 * median(sorted_abs_);
  }
  const bool ready = forces_.size() >= std::max<std::size_t>(8, window_ / 4) && noise_ > 0.0;
  const bool above = ready && r > sigmas_ * noise_;
  switch (phase_) {
    case Phase::idle:
      if (above) {
        phase_ = Phase::active;
        started_ = true;
        held_ = 0;
        ++captures_;
      }
      break;
    case Phase::active:
      if (!(r > off_sigmas_ * noise_)) {
        // The falling sample is the first of the `post` ones.
        if (post_samples_ == 0) {
          phase_ = Phase::idle;
        } else {
          phase_ = Phase::post;
          post_left_ = post_samples_ - 1;
        }
      }
      break;
    case Phase::post:
      if (above) {
        phase_ = Phase::active;
      } else if (post_left_ == 0) {
        phase_ = Phase::idle;
      } else {
        --post_left_;
      }
      break;
  }
  return phase_;
}

std::vector<double> CaptureTrigger::state_reals() const {
  std::vector<double> v{baseline_, noise_, sigmas_, off_sigmas_};
  v.insert(v.end(), forces_.begin(), forces_.end());
  v.insert(v.end(), residuals_.begin(), residuals_.end());
  return v;
}

std::vector<std::int64_t> CaptureTrigger::state_ints() const {
  return {static_cast<std::int64_t>(window_),    static_cast<std::int64_t>(post_samples_),
          static_cast<std::int64_t>(phase_),     static_cast<std::int64_t>(post_left_),
          captures_,                             static_cast<std::int64_t>(forces_.size()),
          static_cast<std::int64_t>(residuals_.size()), static_cast<std::int64_t>(held_)};
}

void CaptureTrigger::restore(const std::vector<double>& reals, const std::vector<std::int64_t>& ints) {
  // 7 integers: a checkpoint from before 2026-12-24 (no held-out count: 0).
  if ((ints.size() != 7 && ints.size() != 8) || (ints.size() == 8 && ints[7] < 0) || ints[0] < 1 || ints[1] < 0 ||
      ints[2] < 0 || ints[2] > 2 || ints[3] < 0 || ints[3] > ints[1] || ints[4] < 0 || ints[5] < 0 ||
      ints[5] != ints[6] || ints[5] > ints[0] || reals.size() != 4 + static_cast<std::size_t>(ints[5] + ints[6]))
    throw std::invalid_argument(
        "capture trigger state: expected 7 or 8 integers (window >= 1, post, phase 0-2, post left <= post, captures, as "
        "many forces as residuals, at most the window, samples held out >= 0) and 4 + 2 x samples reals");
  window_ = static_cast<std::size_t>(ints[0]);
  post_samples_ = static_cast<std::size_t>(ints[1]);
  phase_ = static_cast<Phase>(ints[2]);
  post_left_ = static_cast<std::size_t>(ints[3]);
  captures_ = ints[4];
  held_ = ints.size() == 8 ? static_cast<std::size_t>(ints[7]) : 0;
  baseline_ = reals[0];
  noise_ = reals[1];
  sigmas_ = reals[2];
  off_sigmas_ = reals[3];
  const auto nf = static_cast<std::ptrdiff_t>(ints[5]);
  forces_.assign(reals.begin() + 4, reals.begin() + 4 + nf);
  residuals_.assign(reals.begin() + 4 + nf, reals.end());
  sorted_forces_.assign(forces_.begin(), forces_.end());
  std::sort(sorted_forces_.begin(), sorted_forces_.end());
  sorted_abs_.assign(residuals_.begin(), residuals_.end());
  std::sort(sorted_abs_.begin(), sorted_abs_.end());
  started_ = false;
}

}  // namespace jam
