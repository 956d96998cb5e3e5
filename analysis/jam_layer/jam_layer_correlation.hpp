#pragma once
// Do empty patches sit where jams happened (paper Fig. 8)? Each jam is placed
// in the layer at x_layer, the blade's rear face at its peak force; the layer
// laid just after it, the window [x_layer, x_layer + w], should be emptier
// than the rest.
//
// Statistic: the mean empty fraction of the mask columns inside the union of
// the windows minus that of the columns outside (a difference of fractions;
// > 0: emptier after jams). p-value: a one-sided permutation test - the
// windows (each keeping its width) are placed uniformly at random inside the
// region `permutations` times, and p = (1 + #{statistic >= observed}) /
// (1 + permutations). Deterministic for a given seed.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace jam::jam_layer {

// Which stretch of layer a jam is held responsible for.
//  after_peak: [x_layer, x_layer + max(window, x_rear(t_end) - x_layer)],
//              the layer laid from the peak on (x_layer = x_rear(t_peak));
//  footprint:  [x_front(t_start) - th, x_front(t_end)], every point the
//              blade's bottom face passed over while the jam lasted: the
//              stretch whose powder had to come through the blocked gap.
enum class WindowMode { after_peak, footprint };
std::string_view to_string(WindowMode m);
// Throws std::invalid_argument naming the accepted spellings.
WindowMode parse_window_mode(std::string_view s);

struct CorrelationParams {
  // The default is chosen from the lag scan of the 24-case quick study
  // (docs/pipeline.md, "The jam window").
  WindowMode mode = WindowMode::footprint;
  // [m] after_peak only: least window after x_layer; default 2 D90 of the
  // heap (an arch of the largest particles). The window also covers the
  // layer the blade lays during the rest of the event.
  std::optional<double> window;
  std::size_t permutations = 9999;
  std::int64_t seed = 1;
};

struct JamWindow {
  double x_start = 0.0;  // [m] x_layer of the event
  double width = 0.0;    // [m]
};

struct JamLayerCorrelation {
  std::string method;
  double statistic = 0.0;  // empty fraction inside the windows - outside
  double p_value = 1.0;
  double empty_inside = 0.0, empty_outside = 0.0;
  std::size_t windows = 0;       // events whose window lies in the region
  std::size_t permutations = 0;
  std::uint64_t seed = 0;
};

// The window of one jam in the region [x_min, x_max) under `mode`, the one
// rule of `analyse` and `pool`. x_layer: the blade's rear face at the peak;
// footprint: [x_front(t_start) - th, x_front(t_end)] (x_start, width), which
// also gives after_peak the rest of the event, x_rear(t_end) - x_layer.
// A window is placed only where it fits whole: one cut at a layer end would
// put a jam of the blade's start (or of its stop) on the deposit there.
// An event that started before the blade's cruising speed gets no window
// (before_constant_speed): its x = U t - th is not where its powder went.
// placeable false: the jam lacks what the mode needs (no footprint, no
// x_layer); window nullopt with placeable true: before constant speed, or
// not whole inside the region.
struct WindowPlacement {
  bool placeable = false;
  bool before_constant_speed = false;
  std::optional<JamWindow> window;
};
WindowPlacement place_window(WindowMode mode, std::optional<double> x_layer, std::optional<JamWindow> footprint,
                             std::optional<double> blade_thickness, double min_window, double x_min, double x_max,
                             bool before_constant_speed);

// The building blocks, shared with the pooled test of `jamscope pool`.
struct ColumnSpan {
  std::size_t i0 = 0, len = 0;  // columns [i0, i0 + len)
};
// The column spans of the windows over n columns from x_min, dx wide: a
// window starting outside the columns is left out, one running past the end
// is cut there; each spans at least one column.
std::vector<ColumnSpan> column_spans(std::size_t n, double x_min, double dx, std::span<const JamWindow> windows);
// prefix[i] = sum of the first i column values (size n + 1). The means inside
// the union of the spans and outside it; nullopt when the spans cover every
// column.
std::optional<std::pair<double, double>> inside_outside_means(std::span<const double> prefix,
                                                              std::vector<ColumnSpan> spans);
// Each span moved to a uniformly random start where it fits whole.
void place_at_random(std::vector<ColumnSpan>& spans, std::size_t n, std::mt19937_64& rng);

// column_empty[i]: empty fraction of mask column i, whose centre is at
// x_min + (i + 1/2) dx. Windows starting outside [x_min, x_max) are left out
// (the caller notes them), and a window running past x_max is cut there.
// nullopt when no window is left or the windows cover every column (nothing
// to compare with).
std::optional<JamLayerCorrelation> correlate_jams_with_layer(
    std::span<const double> column_empty, double x_min, double dx,
    std::span<const JamWindow> windows, std::size_t permutations = 9999, std::uint64_t seed = 1);

}  // namespace jam::jam_layer
