#include "analysis/pool/jam_layer_power.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "sim/schema/number_text.hpp"
#include "analysis/stats/statistics.hpp"

namespace jam::pool {

using schema::fixed_or_dash;
using schema::p_number;

using namespace stats;

namespace {

// One case at one depth: its standardised contrast and null.
struct Planted {
  double z = 0.0;
  std::vector<double> z_null;
  double effect = 0.0;
};

struct CaseInput {
  std::string base;
  std::vector<std::uint8_t> empty;
  int nx = 0, ny = 0;
  bool periodic_y = false;
  std::vector<PixelWindow> windows;
  int grain = 1;  // [px] the removal's block: one heap D50
  std::string key;
};

std::optional<Planted> planted_case(const CaseInput& c, double depth, const PowerParams& p, std::size_t depth_index,
                                    std::size_t planting) {
  std::vector<std::uint8_t> empty = c.empty;
  std::mt19937_64 rng = case_stream(p.seed + 7919 * depth_index + 104729 * planting, c.key);
  plant_strips(empty, c.nx, c.ny, c.periodic_y, c.windows, depth, c.grain, rng);
  const EmptyField f = EmptyField::from_empty(c.nx, c.ny, c.periodic_y, empty);
  std::vector<std::string> ignored;
  const auto n = pixel_case_null(f, c.windows, p.permutations, rng, c.key, c.base, ignored);
  if (!n) return std::nullopt;
  Planted out;
  const CaseContrast& k = n->contrast;
  out.effect = k.statistic;
  out.z = (k.statistic - k.null_mean) / k.null_sd;
  out.z_null.resize(n->null.size());
  for (std::size_t i = 0; i < n->null.size(); ++i) out.z_null[i] = (n->null[i] - k.null_mean) / k.null_sd;
  return out;
}

// cases: per case its plantings (at least one each); a draw takes a case, then one of its plantings.
double detection_rate(const std::vector<const std::vector<Planted>*>& cases, std::size_t n, const PowerParams& p,
                      std::mt19937_64& rng) {
  if (cases.empty() || n == 0) return 0.0;
  const std::size_t perms = cases.front()->front().z_null.size();
  std::size_t hits = 0;
  std::vector<double> total(perms);
  for (std::size_t r = 0; r < p.resamples; ++r) {
    std::fill(total.begin(), total.end(), 0.0);
    double t = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::vector<Planted>& plantings = *cases[index_below(rng, cases.size())];
      const Planted& c = plantings[index_below(rng, plantings.size())];
      t += c.z;
      const std::size_t offset = index_below(rng, perms);
      for (std::size_t i = 0; i < perms; ++i) total[i] += c.z_null[(i + offset) % perms];
    }
    hits += permutation_p(total, t) < p.alpha ? 1u : 0u;
  }
  return static_cast<double>(hits) / static_cast<double>(p.resamples);
}

}  // namespace

void plant_strips(std::vector<std::uint8_t>& empty, int nx, int ny, bool periodic_y,
                  const std::vector<PixelWindow>& windows, double depth, int grain, std::mt19937_64& rng) {
  grain = std::max(1, grain);
  // 53 random bits as a uniform [0, 1): the same draw on every standard library.
  const auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (const PixelWindow& w : windows) {
    const int cols = std::min(w.cols, nx), rows = std::min(w.rows, ny);
    // Blocks of grain x grain pixels from the window's corner: a particle's print is removed whole or not at all.
    for (int a0 = 0; a0 < cols; a0 += grain)
      for (int b0 = 0; b0 < rows; b0 += grain) {
        if (!(uniform() < depth)) continue;
        for (int a = a0; a < std::min(cols, a0 + grain); ++a) {
          const int i = (w.i0 + a) % nx;
          for (int b = b0; b < std::min(rows, b0 + grain); ++b) {
            int j = w.j0 + b;
            if (periodic_y || w.rows >= ny) {
              j = ((j % ny) + ny) % ny;
            } else if (j < 0 || j >= ny) {
              continue;
            }
            empty[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)] = 1;
          }
        }
      }
  }
}

PowerSection jam_layer_power(const std::vector<const PoolCase*>& cases, const Windows2DParams& windows,
                             const PowerParams& p, std::vector<std::string>& notes) {
  PowerSection out;
  out.alpha = p.alpha;
  out.target = p.target;
  out.resamples = p.resamples;
  out.permutations = p.permutations;
  out.method =
      "planted strips: each case's real 2D jam windows cut into blocks of one heap D50, each block's cover "
      "removed with probability depth (a particle's print goes whole or not at all), then the 2D test; power = "
      "share of " +
      std::to_string(p.resamples) + " draws of n cases (with replacement) with pooled p < " + p_number(p.alpha) +
      " (each case planted " + std::to_string(p.plantings) +
      " times, a draw takes one); smallest detectable depth: where the power at the given cases reaches " +
      p_number(p.target) +
      " (linear between depths 0.05 .. 1 in steps of 0.05)";

  std::vector<CaseInput> inputs;
  for (const PoolCase* c : cases) {
    if (c->events.empty() || c->mask_file.empty()) continue;
    CaseInput in;
    const CaseWindows2D w = case_windows_2d(*c, windows);
    if (w.windows.empty()) continue;
    try {
      in.empty = case_empty_mask(*c);
      in.nx = c->mask_nx;
      in.ny = c->mask_ny;
    } catch (const std::exception& e) {
      notes.push_back(c->name + ": " + e.what() + ": left out of the power curve");
      continue;
    }
    in.base = c->base;
    in.periodic_y = c->periodic_y;
    const std::optional<double> d50 = c->heap_d50 ? c->heap_d50 : (c->d90 ? std::optional<double>(0.5 * *c->d90) : std::nullopt);
    if (d50 && c->mask_dx > 0.0) in.grain = std::max(1, static_cast<int>(std::lround(*d50 / c->mask_dx)));
    in.windows = w.windows;
    in.key = c->name + "|" + c->dir.string() + "|power";
    inputs.push_back(std::move(in));
  }
  if (inputs.empty()) return out;

  // Depths: the grid of 0.05 .. 1, with the asked depths on it or added.
  std::vector<double> grid;
  for (int k = 1; k <= 20; ++k) grid.push_back(0.05 * k);
  for (double d : p.depths)
    if (std::none_of(grid.begin(), grid.end(), [&](double g) { return std::abs(g - d) < 1e-9; })) grid.push_back(d);
  std::sort(grid.begin(), grid.end());
  // planted[depth][case]: its plantings (one case's few windows make a single planting a coin toss).
  std::vector<std::vector<std::vector<Planted>>> planted(grid.size());
  for (std::size_t d = 0; d < grid.size(); ++d)
    for (const CaseInput& c : inputs) {
      std::vector<Planted> ways;
      for (std::size_t k = 0; k < p.plantings; ++k)
        if (auto one = planted_case(c, grid[d], p, d, k)) ways.push_back(std::move(*one));
      planted[d].push_back(std::move(ways));
    }

  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    groups["all"].push_back(i);
    groups[inputs[i].base].push_back(i);
  }
  std::vector<std::string> order{"all"};
  for (const auto& [g, _] : groups)
    if (g != "all") order.push_back(g);
  std::mt19937_64 rng(p.seed);
  for (const std::string& g : order) {
    const std::vector<std::size_t>& members = groups[g];
    PowerCurve curve;
    curve.group = g;
    curve.cases_given = members.size();
    curve.depths = p.depths;
    curve.case_counts = p.case_counts;
    if (curve.case_counts.empty()) {
      for (std::size_t n : {members.size() / 2, members.size(), 2 * members.size(), 4 * members.size()})
        if (n >= 2 && std::find(curve.case_counts.begin(), curve.case_counts.end(), n) == curve.case_counts.end())
          curve.case_counts.push_back(n);
    }
    const auto at_depth = [&](std::size_t d) {
      std::vector<const std::vector<Planted>*> v;
      for (std::size_t i : members)
        if (!planted[d][i].empty()) v.push_back(&planted[d][i]);
      return v;
    };
    const auto grid_index = [&](double depth) {
      std::size_t best = 0;
      for (std::size_t d = 1; d < grid.size(); ++d)
        if (std::abs(grid[d] - depth) < std::abs(grid[best] - depth)) best = d;
      return best;
    };
    for (double depth : p.depths) {
      const std::vector<const std::vector<Planted>*> v = at_depth(grid_index(depth));
      std::vector<double> row;
      for (std::size_t n : curve.case_counts) row.push_back(detection_rate(v, n, p, rng));
      curve.detection.push_back(std::move(row));
      std::vector<double> effects;
      for (const std::vector<Planted>* c : v)
        for (const Planted& one : *c) effects.push_back(one.effect);
      curve.mean_effect.push_back(effects.empty() ? 0.0 : mean(effects));
    }
    double prev_depth = 0.0, prev_rate = 0.0;
    for (std::size_t d = 0; d < grid.size(); ++d) {
      const double rate = detection_rate(at_depth(d), members.size(), p, rng);
      curve.grid_depths.push_back(grid[d]);
      curve.grid_detection.push_back(rate);
      if (!curve.min_detectable_depth && rate >= p.target) {
        const double t = rate > prev_rate ? (p.target - prev_rate) / (rate - prev_rate) : 1.0;
        curve.min_detectable_depth = prev_depth + std::clamp(t, 0.0, 1.0) * (grid[d] - prev_depth);
      }
      prev_depth = grid[d];
      prev_rate = rate;
    }
    out.curves.push_back(std::move(curve));
  }
  return out;
}

}  // namespace jam::pool
