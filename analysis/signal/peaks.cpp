#include "analysis/signal/peaks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace jam::signal {
namespace {

using Index = std::ptrdiff_t;  // signed, so that walking left past 0 is a plain comparison

// A window or distance this long covers any signal that fits in memory.
// Converting a larger double (or +inf) to an integer is undefined behaviour,
// so such values are taken to mean "the whole signal" before any cast.
constexpr double any_length = 1e15;

// Window half-length for the prominence search, or -1 for the whole signal.
// SciPy rounds wlen up to an integer and uses wlen // 2 on each side.
Index half_window(std::optional<double> wlen) {
  if (!wlen) return -1;
  if (!(*wlen > 1.0)) throw std::invalid_argument("peaks: wlen must be larger than 1");
  if (*wlen >= any_length) return -1;
  return static_cast<Index>(std::ceil(*wlen)) / 2;
}

struct ProminenceOf {
  double prominence;
  std::size_t left_base, right_base;
};

ProminenceOf prominence_of(const std::vector<double>& x, std::size_t peak, Index half) {
  const Index p = static_cast<Index>(peak);
  Index i_min = 0;
  Index i_max = static_cast<Index>(x.size()) - 1;
  if (half >= 0) {
    i_min = std::max(p - half, i_min);
    i_max = std::min(p + half, i_max);
  }
  const double top = x[peak];

  // The strict '<' keeps the base nearest to the peak when the minimum repeats.
  Index left_base = p;
  double left_min = top;
  for (Index i = p; i >= i_min && x[i] <= top; --i) {
    if (x[i] < left_min) {
      left_min = x[i];
      left_base = i;
    }
  }
  Index right_base = p;
  double right_min = top;
  for (Index i = p; i <= i_max && x[i] <= top; ++i) {
    if (x[i] < right_min) {
      right_min = x[i];
      right_base = i;
    }
  }
  return {top - std::max(left_min, right_min), static_cast<std::size_t>(left_base),
          static_cast<std::size_t>(right_base)};
}

struct WidthOf {
  double width, width_height, left_ip, right_ip;
};

WidthOf width_of(const std::vector<double>& x, std::size_t peak, double rel_height,
                 double prominence, std::size_t left_base, std::size_t right_base) {
  const Index p = static_cast<Index>(peak);
  const Index i_min = static_cast<Index>(left_base);
  const Index i_max = static_cast<Index>(right_base);
  const double height = x[peak] - prominence * rel_height;

  Index i = p;
  while (i_min < i && height < x[i]) --i;
  double left_ip = static_cast<double>(i);
  // Below the line means the crossing lies between i and i + 1.
  if (x[i] < height) left_ip += (height - x[i]) / (x[i + 1] - x[i]);

  i = p;
  while (i < i_max && height < x[i]) ++i;
  double right_ip = static_cast<double>(i);
  if (x[i] < height) right_ip -= (height - x[i]) / (x[i - 1] - x[i]);

  return {right_ip - left_ip, height, left_ip, right_ip};
}

void check_rel_height(double rel_height) {
  if (!(rel_height >= 0.0)) throw std::invalid_argument("peaks: rel_height must be >= 0");
}

void check_indices(const std::vector<double>& x, const std::vector<std::size_t>& peaks) {
  for (std::size_t p : peaks) {
    if (p >= x.size()) {
      throw std::invalid_argument("peaks: index " + std::to_string(p) +
                                  " is not a valid index for a signal of " +
                                  std::to_string(x.size()) + " samples");
    }
  }
}

// Plateaus count as one maximum; a plateau touching either end is not a peak,
// because it is not known to fall on that side.
std::vector<Peak> local_maxima(const std::vector<double>& x) {
  std::vector<Peak> peaks;
  if (x.size() < 3) return peaks;
  const std::size_t last = x.size() - 1;
  std::size_t i = 1;
  while (i < last) {
    if (x[i - 1] < x[i]) {
      std::size_t ahead = i + 1;
      while (ahead < last && x[ahead] == x[i]) ++ahead;
      if (x[ahead] < x[i]) {
        Peak pk;
        pk.left_edge = i;
        pk.right_edge = ahead - 1;
        pk.index = (pk.left_edge + pk.right_edge) / 2;
        pk.plateau_size = pk.right_edge - pk.left_edge + 1;
        pk.height = x[pk.index];
        pk.left_threshold = x[pk.index] - x[pk.index - 1];
        pk.right_threshold = x[pk.index] - x[pk.index + 1];
        peaks.push_back(pk);
        i = ahead;  // samples up to ahead are not maxima
      }
    }
    ++i;
  }
  return peaks;
}

template <class Keep>
void keep_if(std::vector<Peak>& peaks, Keep keep) {
  std::erase_if(peaks, [&](const Peak& p) { return !keep(p); });
}

// Visit peaks from highest to lowest and drop every neighbour closer than
// `distance` to a peak that is still kept. Ties go to the later peak, as with
// a stable ascending sort visited from the back (NumPy's default sort leaves
// the order of ties unspecified).
void keep_by_distance(std::vector<Peak>& peaks, double distance) {
  const std::size_t min_gap = distance >= any_length ? std::numeric_limits<std::size_t>::max()
                                                     : static_cast<std::size_t>(std::ceil(distance));
  const std::size_t n = peaks.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return peaks[a].height < peaks[b].height; });
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t r = n; r-- > 0;) {
    const std::size_t j = order[r];
    if (!keep[j]) continue;
    for (std::size_t k = j; k-- > 0 && peaks[j].index - peaks[k].index < min_gap;) keep[k] = 0;
    for (std::size_t k = j + 1; k < n && peaks[k].index - peaks[j].index < min_gap; ++k)
      keep[k] = 0;
  }
  std::size_t out = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (keep[j]) peaks[out++] = peaks[j];
  }
  peaks.resize(out);
}

}  // namespace

std::vector<Peak> find_peaks(const std::vector<double>& x, const PeakOptions& options) {
  if (options.distance && !(*options.distance >= 1.0)) {
    throw std::invalid_argument("peaks: distance must be >= 1");
  }
  const Index half = half_window(options.wlen);
  check_rel_height(options.rel_height);

  std::vector<Peak> peaks = local_maxima(x);
  if (options.plateau_size) {
    keep_if(peaks, [&](const Peak& p) {
      return options.plateau_size->contains(static_cast<double>(p.plateau_size));
    });
  }
  if (options.height) {
    keep_if(peaks, [&](const Peak& p) { return options.height->contains(p.height); });
  }
  if (options.threshold) {
    const Bound& b = *options.threshold;
    keep_if(peaks, [&](const Peak& p) {
      const double lo = std::min(p.left_threshold, p.right_threshold);
      const double hi = std::max(p.left_threshold, p.right_threshold);
      return (!b.min || *b.min <= lo) && (!b.max || hi <= *b.max);
    });
  }
  if (options.distance) keep_by_distance(peaks, *options.distance);

  // Prominence and width come last: they cost a walk along the signal per
  // peak, so they are computed only for the peaks the cheap filters left.
  const bool measure_width = options.measure_all || options.width;
  if (!(measure_width || options.prominence)) return peaks;
  for (Peak& p : peaks) {
    const ProminenceOf pr = prominence_of(x, p.index, half);
    p.prominence = pr.prominence;
    p.left_base = pr.left_base;
    p.right_base = pr.right_base;
  }
  if (options.prominence) {
    keep_if(peaks, [&](const Peak& p) { return options.prominence->contains(p.prominence); });
  }
  if (!measure_width) return peaks;
  for (Peak& p : peaks) {
    const WidthOf w =
        width_of(x, p.index, options.rel_height, p.prominence, p.left_base, p.right_base);
    p.width = w.width;
    p.width_height = w.width_height;
    p.left_ip = w.left_ip;
    p.right_ip = w.right_ip;
  }
  if (options.width) {
    keep_if(peaks, [&](const Peak& p) { return options.width->contains(p.width); });
  }
  return peaks;
}

Prominences peak_prominences(const std::vector<double>& x, const std::vector<std::size_t>& peaks,
                             std::optional<double> wlen) {
  check_indices(x, peaks);
  const Index half = half_window(wlen);
  Prominences out;
  out.prominences.reserve(peaks.size());
  out.left_bases.reserve(peaks.size());
  out.right_bases.reserve(peaks.size());
  for (std::size_t p : peaks) {
    const ProminenceOf pr = prominence_of(x, p, half);
    out.prominences.push_back(pr.prominence);
    out.left_bases.push_back(pr.left_base);
    out.right_bases.push_back(pr.right_base);
  }
  return out;
}

Widths peak_widths(const std::vector<double>& x, const std::vector<std::size_t>& peaks,
                   double rel_height, const Prominences& prominence_data) {
  check_rel_height(rel_height);
  const std::size_t n = peaks.size();
  if (prominence_data.prominences.size() != n || prominence_data.left_bases.size() != n ||
      prominence_data.right_bases.size() != n) {
    throw std::invalid_argument("peaks: prominence data must have the same size as peaks");
  }
  Widths out;
  out.widths.reserve(n);
  out.width_heights.reserve(n);
  out.left_ips.reserve(n);
  out.right_ips.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t p = peaks[k];
    const std::size_t lb = prominence_data.left_bases[k];
    const std::size_t rb = prominence_data.right_bases[k];
    if (!(lb <= p && p <= rb && rb < x.size())) {
      throw std::invalid_argument("peaks: prominence data is invalid for peak " +
                                  std::to_string(p));
    }
    const WidthOf w = width_of(x, p, rel_height, prominence_data.prominences[k], lb, rb);
    out.widths.push_back(w.width);
    out.width_heights.push_back(w.width_height);
    out.left_ips.push_back(w.left_ip);
    out.right_ips.push_back(w.right_ip);
  }
  return out;
}

Widths peak_widths(const std::vector<double>& x, const std::vector<std::size_t>& peaks,
                   double rel_height, std::optional<double> wlen) {
  check_rel_height(rel_height);
  return peak_widths(x, peaks, rel_height, peak_prominences(x, peaks, wlen));
}

}  // namespace jam::signal
