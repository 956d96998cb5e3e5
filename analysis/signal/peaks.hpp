#pragma once
// Peak finding with the semantics of scipy.signal.find_peaks, peak_prominences
// and peak_widths (SciPy >= 1.1), so that thresholds chosen in a notebook carry
// over to the C++ pipeline unchanged. Positions, widths and distances are in
// samples; heights, thresholds and prominences in the unit of x.
//
// Definitions (as in SciPy):
// - A peak is a run of one or more equal samples whose neighbours on both sides
//   are strictly smaller; its index is the middle of the run, rounded down. The
//   first and last sample are never peaks.
// - Threshold: the vertical distance to the direct neighbours,
//   x[p] - x[p-1] and x[p] - x[p+1].
// - Prominence: x[p] minus the higher of the two bases, where each base is the
//   minimum of x between p and the first sample higher than x[p] on that side
//   (or the window edge, or the signal edge). wlen limits the search to
//   [p - wlen/2, p + wlen/2] (wlen rounded up; an even wlen acts as wlen + 1).
// - Width: the distance between the points where a horizontal line at
//   x[p] - rel_height * prominence meets the signal, searched within the bases
//   and linearly interpolated between samples.
//
// Filters run in SciPy's order: plateau size, height, threshold, distance,
// prominence, width. The order matters only for distance, which competes among
// the peaks left by the earlier filters. Every property is a function of x and
// the peak alone, so by default all of them are filled for every returned
// peak, whether or not a filter asked for it (see PeakOptions::measure_all).
//
// Not supported: per-sample (array) bounds, and NaN in x (results undefined).
#include <cstddef>
#include <optional>
#include <vector>

namespace jam::signal {

// An interval for a peak property; both ends inclusive, either may be open.
struct Bound {
  std::optional<double> min;
  std::optional<double> max;

  static Bound at_least(double v) { return {v, std::nullopt}; }
  static Bound at_most(double v) { return {std::nullopt, v}; }
  static Bound between(double lo, double hi) { return {lo, hi}; }
  bool contains(double v) const { return (!min || *min <= v) && (!max || v <= *max); }
};

struct PeakOptions {
  std::optional<Bound> height;     // x[p]
  std::optional<Bound> threshold;  // min of both thresholds >= min, max of both <= max
  std::optional<double> distance;  // [samples] >= 1; higher peaks are kept first
  std::optional<Bound> prominence;
  std::optional<Bound> width;         // [samples], at rel_height
  std::optional<double> wlen;         // [samples] > 1; nullopt: whole signal
  double rel_height = 0.5;            // >= 0; 1.0 measures at the higher base
  std::optional<Bound> plateau_size;  // [samples]
  // false: measure prominence only when prominence or width is filtered on, and
  // width only when width is, as SciPy does; the other fields stay 0. Without
  // wlen each prominence walks to the next higher sample, which on a long
  // trending signal approaches O(n) per peak.
  bool measure_all = true;
};

struct Peak {
  std::size_t index = 0;         // middle of the plateau, rounded down
  double height = 0.0;           // x[index]
  double left_threshold = 0.0;   // x[index] - x[index - 1]
  double right_threshold = 0.0;  // x[index] - x[index + 1]
  double prominence = 0.0;
  std::size_t left_base = 0;
  std::size_t right_base = 0;
  double width = 0.0;         // [samples] right_ip - left_ip
  double width_height = 0.0;  // height of the line the width was measured on
  double left_ip = 0.0;       // [samples] interpolated intersection positions
  double right_ip = 0.0;
  std::size_t plateau_size = 1;  // right_edge - left_edge + 1
  std::size_t left_edge = 0;
  std::size_t right_edge = 0;
};

// Peaks sorted by index. Throws std::invalid_argument for distance < 1,
// wlen <= 1 or rel_height < 0.
std::vector<Peak> find_peaks(const std::vector<double>& x, const PeakOptions& options = {});

struct Prominences {
  std::vector<double> prominences;
  std::vector<std::size_t> left_bases;
  std::vector<std::size_t> right_bases;
};

// Prominence of arbitrary sample indices (they need not be local maxima).
// Throws std::invalid_argument for an index outside x or wlen <= 1.
Prominences peak_prominences(const std::vector<double>& x, const std::vector<std::size_t>& peaks,
                             std::optional<double> wlen = std::nullopt);

struct Widths {
  std::vector<double> widths;  // [samples]
  std::vector<double> width_heights;
  std::vector<double> left_ips;   // [samples]
  std::vector<double> right_ips;  // [samples]
};

// Widths from prominence data computed beforehand (e.g. with another wlen).
// Throws std::invalid_argument for rel_height < 0, mismatched sizes, or bases
// that do not satisfy 0 <= left_base <= peak <= right_base < x.size().
Widths peak_widths(const std::vector<double>& x, const std::vector<std::size_t>& peaks,
                   double rel_height, const Prominences& prominence_data);

// Widths with the prominences computed here, with window wlen.
Widths peak_widths(const std::vector<double>& x, const std::vector<std::size_t>& peaks,
                   double rel_height = 0.5, std::optional<double> wlen = std::nullopt);

}  // namespace jam::signal
