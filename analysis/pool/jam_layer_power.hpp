#pragma once
// Can the 2D jam -> empty-patch test see the paper's effect at all? Without
// this, "not shown" cannot be told from "not visible with these cases".
//
// Planted effect: in each real case, inside its real 2D jam windows (the
// real jams' places, jam_windows_2d.hpp), the windows are cut into square
// blocks of one heap D50 and each block's cover is removed with probability
// `depth` (0.25, 0.5, 1: about a quarter, half, all of the particles
// removed). A block per particle keeps the removal as lumpy as removing
// particles: a 0.4 mm x 1 mm window holds some ten of them, and thinning
// single pixels would make a small depth look far easier to see than it
// is. The same test is run on the planted layers.
// Power at n cases: n cases drawn with replacement from the given ones,
// their standardised contrasts summed against the sum of their nulls (each
// drawn case's null read from a random offset, so a case drawn twice
// contributes two independent null draws) and from one of its `plantings`
// (a case of three windows planted once would decide the curve by a coin
// toss), `resamples` times; the share of
// draws with p < alpha. The smallest detectable depth is where the power at
// the given number of cases first reaches `target`, interpolated linearly
// on a grid of depths 0.05 .. 1.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/pool/jam_windows_2d.hpp"
#include "analysis/pool/pool_inputs.hpp"

namespace jam::pool {

struct PowerParams {
  std::vector<double> depths{0.25, 0.5, 1.0};
  std::vector<std::size_t> case_counts;  // empty: given / 2, given, 2 given, 4 given
  std::size_t resamples = 200;
  std::size_t permutations = 499;  // per case, depth and planting
  std::size_t plantings = 4;       // independent plantings per case and depth
  double alpha = 0.05;
  double target = 0.8;
  std::uint64_t seed = 3;
};

struct PowerCurve {
  std::string group;  // "all" or a base
  std::size_t cases_given = 0;
  std::vector<double> depths;
  std::vector<std::size_t> case_counts;
  std::vector<std::vector<double>> detection;  // [depth][case count]
  std::vector<double> mean_effect;             // [depth] mean planted contrast over the cases (empty fraction)
  std::vector<double> grid_depths, grid_detection;  // at the given number of cases
  std::optional<double> min_detectable_depth;       // nullopt: not reached at depth 1
};

struct PowerSection {
  std::string method;
  double alpha = 0.05, target = 0.8;
  std::size_t resamples = 0, permutations = 0;
  std::vector<PowerCurve> curves;  // "all", then each base
};

PowerSection jam_layer_power(const std::vector<const PoolCase*>& cases, const Windows2DParams& windows,
                             const PowerParams& p, std::vector<std::string>& notes);

// The planted mask (in place): every grain x grain block of each window,
// from its corner, emptied whole with probability depth.
void plant_strips(std::vector<std::uint8_t>& empty, int nx, int ny, bool periodic_y,
                  const std::vector<PixelWindow>& windows, double depth, int grain, std::mt19937_64& rng);

}  // namespace jam::pool
