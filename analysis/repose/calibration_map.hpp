#pragma once
// A calibration sweep's results (docs/calibration.md): funnel tests at points of one or
// two varied inputs (a grid, or a list of model choices), each repeated over seeds. Per
// point the mean angle of repose with its seed-to-seed standard deviation and the 95 %
// interval of the mean (Student's t), the bulk density likewise, and whether the target
// angle lies in that interval. Over a numeric input, the iso-target curve: where the mean
// angle crosses the target (linear interpolation between grid points, along each input),
// with the range of the input over which the target stays inside the interval as its
// uncertainty.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace jam::repose {

struct CalibrationRun {
  std::int64_t seed = 0;
  bool done = false;
  std::string error;                   // why not, when not done
  std::optional<double> angle_deg, spread_deg, bulk_density;  // [deg], [deg], [kg m-3]
  std::string end;                     // "at_rest" | "max_time"
  std::int64_t retained_in_funnel = 0, particles = 0;
  double simulate_seconds = 0.0, particle_steps_per_second = 0.0;
};

struct CalibrationPoint {
  std::string name;  // its folder
  std::vector<std::pair<std::string, std::string>> values;  // the varied inputs, key and value as given
  std::vector<CalibrationRun> runs;
  // Filled by summarise_calibration, over the valid runs (see kept_run):
  std::size_t n = 0;
  std::size_t clogged = 0;  // runs left out: the funnel held more than 5 % of the fill, or never came to rest
  double angle_mean = 0.0, angle_sd = 0.0, ci_low = 0.0, ci_high = 0.0;  // [deg]; sd and ci NaN for n < 2
  double density_mean = 0.0, density_sd = 0.0;                           // [kg m-3]; NaN without values
  std::optional<bool> reproduces;  // the target within the 95 % interval (n >= 2)
  bool within_one_sd = false;      // |mean - target| <= sd
  // The 95 % interval of the mean from the seed SD pooled over the map's points
  // (CalibrationMap::pooled_sd), and whether the target lies in it; NaN / none without one.
  double pooled_low = 0.0, pooled_high = 0.0;  // [deg]
  std::optional<bool> reproduces_pooled;
};

// One point of the iso-target curve: along input `along` (an index into keys), at `level`
// of the other input (none for one input), the value where the mean angle meets the
// target. A grid of two inputs is crossed along both, so the curve is found where it runs
// nearly parallel to either axis.
struct IsoTarget {
  std::size_t along = 0;
  std::optional<double> level;
  double value = 0.0;
  std::optional<double> low, high;  // the target inside the 95 % interval; none: beyond the grid
  double line_min = 0.0, line_max = 0.0;  // the span of the line of points it was found on
};

struct CalibrationMap {
  std::vector<std::string> keys;  // the varied inputs, in the order given
  double target_angle = 42.0;     // [deg]
  std::vector<CalibrationPoint> points;
  // The seed-to-seed SD of the angle pooled over the points with n >= 2, sqrt(sum (n-1) s^2 /
  // sum (n-1)), and its degrees of freedom: the seeds' scatter is one property of the test
  // (the same geometry and rest rule at every point), so a grid of 2 seeds a point still
  // has a usable interval (t with 6 degrees of freedom for 6 points, not 1). The iso-target
  // bars use it when there are more degrees of freedom than one point's.
  double pooled_sd = 0.0;  // [deg]; NaN when no point has 2 runs
  std::size_t pooled_df = 0;
  bool iso_bars_pooled = false;  // whether the iso-target bars use the pooled intervals
  std::vector<IsoTarget> iso;
  std::vector<std::string> notes;
};

// Whether a run measures a repose angle at all: it came to rest, and its funnel let out
// at least 95 % of the fill. A funnel that arched holds the heap back, and what fell
// is not the heap the test is about.
bool kept_run(const CalibrationRun& r);

// Fills each point's statistics and the iso-target curve (numeric inputs only).
void summarise_calibration(CalibrationMap& m);

nlohmann::json calibration_json(const CalibrationMap& m);
// One row per run: the point's values, the seed, angle, spread, bulk density, end,
// retained particles and cost.
std::string calibration_runs_csv(const CalibrationMap& m);
// The angle (mean, +/- sd, each seed) and the bulk density against the first input, a
// line per level of the second, the target as a line; for two numeric inputs the plane of
// both below: each grid point's mean angle (a cross where every run arched) and the
// iso-target curve with its bars. Categorical points (model choices) are spread along x in
// order.
std::vector<std::uint8_t> calibration_png(const CalibrationMap& m);

}  // namespace jam::repose
