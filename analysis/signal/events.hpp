#pragma once
// Jamming events on a sampled force signal (paper section 3.2: a jam shows as
// a large force peak; a short jam vanishes within about a millisecond, a long
// jam holds a large force for tens of milliseconds).
//
// Method:
//  1. baseline = rolling median of the force over `baseline_span`; the
//     residual r = force - baseline is the force the jam adds.
//  2. noise sigma = MAD of r (robust: events are a minority of samples).
//  3. peaks of r with find_peaks semantics, kept when r >= min_height and
//     prominence >= min_prominence (window wlen = the baseline window).
//  4. each peak spans from where r rises above edge_threshold before it to
//     where r falls back to it after it (linearly interpolated crossings);
//     spans that overlap or lie closer than merge_gap are one event, so the
//     fluctuations of one long jam do not count as many jams.
//  5. optionally (default) once more with the event spans left out of the
//     baseline and the noise, so that a long jam neither lifts the baseline
//     under itself nor inflates sigma.
// Thresholds default to multiples of sigma and times default to spans in
// seconds converted with the median sampling interval, so the same defaults
// apply to signals of any force scale and sampling rate.
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

namespace jam::signal {

enum class JamClass { short_jam, long_jam };

// "short" / "long", the spelling of summary.json.
std::string_view to_string(JamClass c);

enum class NoiseEstimate {
  residual_mad,    // mad_sigma(force - baseline): every fluctuation the baseline does not follow
  difference_mad,  // mad_sigma(diff(force)) / sqrt(2): white noise only, no baseline needed
};

struct JamEventParams {
  // Several times the longest jam (27 ms in the paper), so a jam fills too
  // little of the window to move the median, yet short against the slow
  // change of the heap force over a spreading pass (~0.5 s).
  double baseline_span = 0.1;  // [s]
  // Second pass with the first pass's event spans left out of baseline and noise.
  bool refine_baseline = true;

  NoiseEstimate noise_estimate = NoiseEstimate::residual_mad;
  std::optional<double> noise;  // [N] sigma; replaces the estimate

  // Gaussian noise exceeds 5 sigma in 2.9e-7 of samples, one false event per
  // ~3.5e6 samples (350 s at 0.1 ms), while the jams of interest are far larger.
  double height_sigmas = 5.0;
  std::optional<double> min_height;  // [N] above baseline; replaces height_sigmas * sigma
  // The peak must also stand out within one baseline window of its own
  // surroundings; a weaker bump inside a jam falls into the jam's span anyway.
  double prominence_sigmas = 5.0;
  std::optional<double> min_prominence;  // [N]; replaces prominence_sigmas * sigma
  // Noise alone exceeds 2 sigma in 2 % of samples, so spans rarely run on into
  // noise, while a >= 5 sigma jam is above it for nearly all of its duration.
  double edge_sigmas = 2.0;
  std::optional<double> edge_threshold;  // [N] above baseline; replaces edge_sigmas * sigma

  // Dips shorter than the life of a short jam (~1 ms) are fluctuations inside
  // one jam; the default is max(1 ms, 3 samples) so coarse sampling still
  // bridges single-sample dips.
  std::optional<double> merge_gap;  // [s]
  // Between a short jam (~1 ms) and the shortest long jam (~10 ms).
  double long_min_duration = 0.005;  // [s]
};

struct JamEvent {
  double t_start = 0.0;       // [s] rising crossing of edge_threshold
  double t_peak = 0.0;        // [s] sample of the highest merged peak
  double t_end = 0.0;         // [s] falling crossing of edge_threshold
  double duration = 0.0;      // [s] t_end - t_start
  double impulse = 0.0;       // [N s] integral of force - baseline over [t_start, t_end]
  double peak_force = 0.0;    // [N] raw force at t_peak
  double excess_force = 0.0;  // [N] force - baseline at t_peak
  double prominence = 0.0;    // [N] of the peak at t_peak, in the residual
  JamClass jam_class = JamClass::short_jam;
  std::size_t i_start = 0;  // first sample above edge_threshold
  std::size_t i_peak = 0;
  std::size_t i_end = 0;       // last sample above edge_threshold
  std::size_t peak_count = 0;  // peaks merged into this event
};

// The parameters as resolved from the data, for a caller to echo.
struct JamEventSettings {
  double dt = 0.0;                  // [s] median sampling interval
  std::size_t baseline_window = 0;  // [samples] odd
  double noise = 0.0;               // [N] sigma
  double min_height = 0.0;          // [N]
  double min_prominence = 0.0;      // [N]
  double edge_threshold = 0.0;      // [N]
  double merge_gap = 0.0;           // [s]
  double long_min_duration = 0.0;   // [s]
  bool baseline_refined = false;    // the second pass ran
};

struct JamEvents {
  std::vector<JamEvent> events;  // sorted by t_start
  std::vector<double> baseline;  // [N] per sample, the one the events were found on
  JamEventSettings settings;

  std::size_t count(JamClass c) const;
};

// t strictly increasing [s], force [N], same size. Throws
// std::invalid_argument otherwise, or for a non-positive time parameter.
JamEvents find_jam_events(const std::vector<double>& t, const std::vector<double>& force,
                          const JamEventParams& params = {});

}  // namespace jam::signal
