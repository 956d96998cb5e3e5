#include "analysis/jam_layer/jam_layer_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace jam::jam_layer {

std::string_view to_string(WindowMode m) {
  return m == WindowMode::footprint ? "footprint" : "after_peak";
}

WindowMode parse_window_mode(std::string_view s) {
  if (s == "footprint") return WindowMode::footprint;
  if (s == "after_peak") return WindowMode::after_peak;
  throw std::invalid_argument("expected \"footprint\" or \"after_peak\", got \"" + std::string(s) + "\"");
}

WindowPlacement place_window(WindowMode mode, std::optional<double> x_layer, std::optional<JamWindow> footprint,
                             std::optional<double> blade_thickness, double min_window, double x_min, double x_max,
                             bool before_constant_speed) {
  WindowPlacement p;
  // A window whose edge sits on a layer end within rounding still fits.
  const double slack = 1e-9 * std::max(1.0, std::abs(x_max - x_min));
  const auto fits = [&](double lo, double hi) { return lo >= x_min - slack && hi <= x_max + slack && hi > lo; };
  if (mode == WindowMode::footprint) {
    if (!footprint) return p;
    p.placeable = true;
    if (before_constant_speed) {
      p.before_constant_speed = true;
      return p;
    }
    if (fits(footprint->x_start, footprint->x_start + footprint->width)) p.window = footprint;
    return p;
  }
  if (!x_layer) return p;
  p.placeable = true;
  if (before_constant_speed) {
    p.before_constant_speed = true;
    return p;
  }
  double rest = 0.0;
  if (footprint && blade_thickness) rest = footprint->x_start + footprint->width - *blade_thickness - *x_layer;
  const JamWindow w{*x_layer, std::max(min_window, rest)};
  if (fits(w.x_start, w.x_start + w.width)) p.window = w;
  return p;
}

std::vector<ColumnSpan> column_spans(std::size_t n, double x_min, double dx, std::span<const JamWindow> windows) {
  if (!(dx > 0.0)) throw std::invalid_argument("column_spans: expected dx > 0");
  std::vector<ColumnSpan> spans;
  for (const JamWindow& w : windows) {
    // The column holding x_start; the slack keeps a start on a column edge in that column.
    const double i = std::floor((w.x_start - x_min) / dx + 1e-9);
    if (!(i >= 0.0) || i >= static_cast<double>(n)) continue;
    const auto i0 = static_cast<std::size_t>(i);
    const auto len = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(w.width / dx)));
    spans.push_back({i0, std::min(len, n - i0)});
  }
  return spans;
}

std::optional<std::pair<double, double>> inside_outside_means(std::span<const double> prefix,
                                                              std::vector<ColumnSpan> spans) {
  const std::size_t n = prefix.size() - 1;
  std::sort(spans.begin(), spans.end(), [](const ColumnSpan& a, const ColumnSpan& b) { return a.i0 < b.i0; });
  double sum_in = 0.0;
  std::size_t n_in = 0, open_from = 0, open_to = 0;
  bool open = false;
  const auto close = [&] {
    sum_in += prefix[open_to] - prefix[open_from];
    n_in += open_to - open_from;
  };
  for (const ColumnSpan& s : spans) {
    const std::size_t e = std::min(n, s.i0 + s.len);
    if (open && s.i0 <= open_to) {
      open_to = std::max(open_to, e);
      continue;
    }
    if (open) close();
    open = true;
    open_from = s.i0;
    open_to = e;
  }
  if (open) close();
  if (n_in == 0 || n_in >= n) return std::nullopt;
  const double total = prefix[n];
  return std::make_pair(sum_in / static_cast<double>(n_in), (total - sum_in) / static_cast<double>(n - n_in));
}

void place_at_random(std::vector<ColumnSpan>& spans, std::size_t n, std::mt19937_64& rng) {
  for (ColumnSpan& s : spans) {
    // Whole windows only, as the observed ones would be inside a longer layer.
    const std::size_t room = n - s.len + 1;
    s.i0 = static_cast<std::size_t>(rng() % room);
  }
}

std::optional<JamLayerCorrelation> correlate_jams_with_layer(std::span<const double> column_empty,
                                                             double x_min, double dx,
                                                             std::span<const JamWindow> windows,
                                                             std::size_t permutations,
                                                             std::uint64_t seed) {
  if (!(dx > 0.0)) throw std::invalid_argument("correlate_jams_with_layer: expected dx > 0");
  const std::size_t n = column_empty.size();
  if (n == 0) return std::nullopt;
  const std::vector<ColumnSpan> spans = column_spans(n, x_min, dx, windows);
  if (spans.empty()) return std::nullopt;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + column_empty[i];

  const auto observed = inside_outside_means(prefix, spans);
  if (!observed) return std::nullopt;

  JamLayerCorrelation c;
  c.method =
      "difference of the mean empty fraction of the layer inside each jam's window and elsewhere; "
      "one-sided permutation p-value with the windows placed uniformly at random in the layer region";
  c.empty_inside = observed->first;
  c.empty_outside = observed->second;
  c.statistic = observed->first - observed->second;
  c.windows = spans.size();
  c.permutations = permutations;
  c.seed = seed;

  std::mt19937_64 rng(seed);
  std::size_t at_least = 0;
  std::vector<ColumnSpan> shuffled = spans;
  for (std::size_t k = 0; k < permutations; ++k) {
    place_at_random(shuffled, n, rng);
    const auto io = inside_outside_means(prefix, shuffled);
    // A placement that covers every column leaves nothing outside: it counts as no contrast.
    const double d = io ? io->first - io->second : 0.0;
    if (d >= c.statistic - 1e-12) ++at_least;
  }
  c.p_value = static_cast<double>(1 + at_least) / static_cast<double>(1 + permutations);
  return c;
}

}  // namespace jam::jam_layer
