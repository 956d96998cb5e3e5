#pragma once
// Slowly varying baselines and robust noise levels of a sampled signal.
//
// Rolling windows are centred, `window` samples long (odd), and clipped to the
// signal at the ends: sample i sees [i - window/2, i + window/2] ∩ [0, n-1], so
// the first and last window/2 samples use a shorter, one-sided window. Clipping
// (rather than padding) never invents data and keeps at least window/2 + 1
// samples in every window. Cost: O(n log window).
#include <cstddef>
#include <vector>

namespace jam::signal {

// The q-th percentile (0 <= q <= 100) of each window, interpolated linearly
// between order statistics (NumPy's default method). Samples flagged in
// `exclude` (same size as x, or empty for none) are left out of every window,
// e.g. to keep known events from lifting the baseline; where a window holds
// no usable sample the result is interpolated linearly between the nearest
// windows that do. Throws std::invalid_argument for an even or zero window,
// q outside [0, 100], a mis-sized mask, or a mask that excludes everything.
std::vector<double> rolling_percentile(const std::vector<double>& x, std::size_t window, double q,
                                       const std::vector<bool>& exclude = {});

// rolling_percentile with q = 50.
std::vector<double> rolling_median(const std::vector<double>& x, std::size_t window,
                                   const std::vector<bool>& exclude = {});

// Median (mean of the two middle values for an even count); NaN when empty.
double median(std::vector<double> values);

// Median absolute deviation scaled by 1.4826, which makes it an estimate of
// the standard deviation for Gaussian data while tolerating up to half of the
// values being outliers (events). NaN when empty.
double mad_sigma(std::vector<double> values);

// Noise sigma of x around a baseline: mad_sigma(x - baseline) over the samples
// not flagged in `exclude`. Sees all noise that the baseline does not follow,
// including correlated (coloured) noise. Throws std::invalid_argument on
// mismatched sizes.
double noise_sigma_residual(const std::vector<double>& x, const std::vector<double>& baseline,
                            const std::vector<bool>& exclude = {});

// Noise sigma from first differences: mad_sigma(diff(x)) / sqrt(2), exact for
// white noise and blind to any drift slower than one sample, so it needs no
// baseline. It underestimates noise that is correlated over several samples.
double noise_sigma_differences(const std::vector<double>& x);

}  // namespace jam::signal
