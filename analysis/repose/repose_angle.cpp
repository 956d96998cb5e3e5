#include "analysis/repose/repose_angle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam::repose {

namespace {

using schema::kNaN;
// The particles whose tops lie this close to the heap's top (a fraction of its height)
// locate the axis: few enough to sit at the apex, many enough not to be one grain.
constexpr double kApexFraction = 0.1;
// The core stays this many median diameters below the fitted surface, under the rough
// top layer that the surface bins ride on.
constexpr double kCoreSkin = 2.0;
// Surfaces closer than this (median diameters) count as touching. A heap at rest has its
// contacts overlapping; the margin keeps a heap given as loose points (a synthetic one, or
// one sampled without its contacts) whole, while a grain half a diameter clear of
// everything is not the heap.
constexpr double kContactTolerance = 0.5;
// Share of a periodic box's y strips the upper half of a ridge covers.
constexpr double kRidgeCover = 0.9;


void check_params(const std::string& source, const ReposeParams& p) {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw ConfigError(source, key, what);
  };
  if (p.sectors < 1 || p.sectors > 360) bad("sectors", "expected 1 to 360 directions, got " + std::to_string(p.sectors));
  if (!(p.bin_width >= 0.0) || !std::isfinite(p.bin_width)) bad("bin_width", "expected a width >= 0 [m], got " + schema::general(p.bin_width, 3));
  if (!(p.fit_low > 0.0 && p.fit_low < p.fit_high && p.fit_high < 1.0))
    bad("fit_window", "expected 0 < low < high < 1 (fractions of the heap height), got " + schema::general(p.fit_low, 3) + " .. " +
                          schema::general(p.fit_high, 3));
  if (p.min_bins < 3) bad("min_bins", "expected at least 3 bins (a line and a residual), got " + std::to_string(p.min_bins));
  if (!(p.particle_density >= 0.0) || !std::isfinite(p.particle_density))
    bad("particle_density", "expected a density >= 0 [kg m-3], got " + schema::general(p.particle_density, 3));
}

struct Line {
  double intercept = 0.0, slope = 0.0, r_squared = 0.0;
};

Line least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  Line l;
  l.slope = sxx > 0.0 ? sxy / sxx : 0.0;
  l.intercept = my - l.slope * mx;
  l.r_squared = syy > 0.0 ? sxy * sxy / (sxx * syy) : 0.0;
  return l;
}

// Bins from the apex outward: the window starts at the first bin at or below fit_high H
// and ends before the first bin below fit_low H; empty bins inside it are passed over.
void fit_direction(DirectionFit& d, double H, const ReposeParams& p) {
  const std::size_t n = d.height.size();
  std::size_t b = 0;
  while (b < n && !(d.height[b] <= p.fit_high * H)) ++b;
  d.first_bin = b;
  std::vector<double> x, y;
  std::size_t last = b;
  for (; b < n; ++b) {
    if (!std::isfinite(d.height[b])) continue;
    if (d.height[b] < p.fit_low * H) break;
    x.push_back(d.r[b]);
    y.push_back(d.height[b]);
    last = b;
  }
  d.bins = x.size();
  if (x.size() < p.min_bins) {
    d.why_not = "the window " + schema::general(p.fit_low, 2) + "-" + schema::general(p.fit_high, 2) + " of the height holds " +
                std::to_string(x.size()) + " bins, fewer than " + std::to_string(p.min_bins);
    return;
  }
  const Line l = least_squares(x, y);
  if (!(l.slope < 0.0)) {
    d.why_not = "the surface does not fall away from the axis (slope " + schema::general(l.slope, 3) + ")";
    return;
  }
  d.fitted = true;
  d.slope = l.slope;
  d.intercept = l.intercept;
  d.r_squared = l.r_squared;
  d.angle = std::atan(-l.slope);
  d.r_min = x.front();
  d.r_max = d.r[last];
  d.base_radius = -l.intercept / l.slope;
}

// The particles of kept that reach the base through a chain of contacts (surfaces closer
// than tol). The rest, grains still falling or left in a funnel above the heap, are not
// the heap: they would set its height and its top. A hash grid of cells as wide as the
// largest contact distance finds each particle's neighbours in the 27 cells around it.
std::vector<std::size_t> connected_to_base(const HeapInput& heap, const std::vector<std::size_t>& kept, double base_z,
                                           double tol) {
  double r_max = 0.0;
  for (std::size_t i : kept) r_max = std::max(r_max, heap.radius[i]);
  const double cell = 2.0 * r_max + tol;
  const bool periodic = heap.period_y > 0.0;
  const long ny_cells = periodic ? std::max(1L, static_cast<long>(heap.period_y / cell)) : 0;
  const double cy = periodic ? heap.period_y / static_cast<double>(ny_cells) : cell;
  auto key = [&](long a, long b, long c) {
    if (periodic) b = ((b % ny_cells) + ny_cells) % ny_cells;
    return (static_cast<std::uint64_t>(a & 0x1fffff) << 42) | (static_cast<std::uint64_t>(b & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(c & 0x1fffff);
  };
  auto cell_of = [&](std::size_t i, int axis) {
    const double size = axis == 1 ? cy : cell;
    return static_cast<long>(std::floor(heap.position[i][static_cast<std::size_t>(axis)] / size));
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t k = 0; k < kept.size(); ++k)
    grid[key(cell_of(kept[k], 0), cell_of(kept[k], 1), cell_of(kept[k], 2))].push_back(k);
  std::vector<std::size_t> parent(kept.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const std::size_t i = kept[k];
    const long a = cell_of(i, 0), b = cell_of(i, 1), c = cell_of(i, 2);
    for (long da = -1; da <= 1; ++da)
      for (long db = -1; db <= 1; ++db)
        for (long dc = -1; dc <= 1; ++dc) {
          const auto it = grid.find(key(a + da, b + db, c + dc));
          if (it == grid.end()) continue;
          for (std::size_t m : it->second) {
            if (m <= k) continue;
            const std::size_t j = kept[m];
            double dy = heap.position[i][1] - heap.position[j][1];
            if (periodic) dy -= heap.period_y * std::round(dy / heap.period_y);
            const double dist = std::hypot(heap.position[i][0] - heap.position[j][0], dy,
                                           heap.position[i][2] - heap.position[j][2]);
            if (dist <= heap.radius[i] + heap.radius[j] + tol) parent[find(k)] = find(m);
          }
        }
  }
  std::vector<bool> grounded(kept.size(), false);
  for (std::size_t k = 0; k < kept.size(); ++k)
    if (heap.position[kept[k]][2] - heap.radius[kept[k]] <= base_z + tol) grounded[find(k)] = true;
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < kept.size(); ++k)
    if (grounded[find(k)]) out.push_back(kept[k]);
  return out;
}

double median_of(std::vector<double> v) {
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

// A heap in a box periodic along y is a ridge when its upper half fills the period: the
// particles whose tops reach half the heap's height cover at least kRidgeCover of the
// period's strips (one bin wide). The upper half of a cone covers its own base radius
// only, well under the period of any box it fits in without touching its image.
bool spans_the_period(const HeapInput& heap, const std::vector<std::size_t>& kept, double base_z, double height,
                      double bin) {
  const std::size_t n = std::max<std::size_t>(1, static_cast<std::size_t>(heap.period_y / bin));
  const double strip = heap.period_y / static_cast<double>(n);
  std::vector<char> covered(n, 0);
  for (std::size_t i : kept) {
    if (heap.position[i][2] + heap.radius[i] - base_z < 0.5 * height) continue;
    const double y = heap.position[i][1], r = heap.radius[i];
    const long a = static_cast<long>(std::floor((y - r) / strip)), b = static_cast<long>(std::floor((y + r) / strip));
    for (long k = a; k <= b; ++k) covered[static_cast<std::size_t>(((k % static_cast<long>(n)) + static_cast<long>(n)) % static_cast<long>(n))] = 1;
  }
  std::size_t c = 0;
  for (char v : covered) c += v ? 1u : 0u;
  return static_cast<double>(c) >= kRidgeCover * static_cast<double>(n);
}

}  // namespace

Repose measure_repose(const HeapInput& heap, const ReposeParams& p) {
  check_params(heap.source, p);
  if (heap.position.size() != heap.radius.size())
    throw Error(heap.source + ": /particles/grains: expected one radius per position, got " +
                std::to_string(heap.position.size()) + " positions and " + std::to_string(heap.radius.size()) + " radii");
  if (heap.position.empty())
    throw Error(heap.source + ": /particles/grains/position: expected the particles of a heap, got none");
  if (!heap.base_z)
    throw Error(heap.source + ": /parameters/base_top_z: expected the height of the base's top (or --base-z), got none");

  Repose out;
  out.source = heap.source;
  out.base_z = *heap.base_z;
  out.base_from = heap.base_from;
  out.geometry = "cone";
  out.particle_count = heap.position.size();
  out.fit_low = p.fit_low;
  out.fit_high = p.fit_high;

  std::vector<std::size_t> kept;
  std::vector<double> diameters;
  for (std::size_t i = 0; i < heap.position.size(); ++i) {
    if (heap.position[i][2] < out.base_z) {
      ++out.below_base;
      continue;
    }
    kept.push_back(i);
    diameters.push_back(2.0 * heap.radius[i]);
  }
  if (out.below_base > 0)
    out.notes.push_back(std::to_string(out.below_base) + " particles with their centre below the base are left out");
  if (kept.empty())
    throw Error(heap.source + ": /particles/grains/position: expected particles above the base at z = " +
                schema::general(out.base_z, 3) + " m (" + out.base_from + "), got none of " + std::to_string(out.particle_count));
  out.median_diameter = median_of(diameters);
  const double d50 = out.median_diameter;
  {
    const std::size_t before = kept.size();
    kept = connected_to_base(heap, kept, out.base_z, kContactTolerance * d50);
    out.not_connected = before - kept.size();
    if (out.not_connected > 0)
      out.notes.push_back(std::to_string(out.not_connected) +
                          " particles not connected to the base through contacts (falling, or left above the heap) "
                          "are left out");
    if (kept.empty())
      throw Error(heap.source + ": /particles/grains/position: expected a heap on the base at z = " + schema::general(out.base_z, 3) +
                  " m (" + out.base_from + "), got no particle touching it");
  }
  out.bin_width = p.bin_width > 0.0 ? p.bin_width : 2.0 * d50;
  const double w = out.bin_width;

  auto top = [&](std::size_t i) { return heap.position[i][2] + heap.radius[i] - out.base_z; };
  for (std::size_t i : kept) out.heap_height = std::max(out.heap_height, top(i));
  const double H = out.heap_height;
  if (heap.period_y > 0.0 && spans_the_period(heap, kept, out.base_z, H, w)) out.geometry = "ridge";

  // The axis through the top.
  double sx = 0.0, sy = 0.0, sv = 0.0;
  for (std::size_t i : kept) {
    if (top(i) < (1.0 - kApexFraction) * H) continue;
    const double v = std::pow(heap.radius[i], 3);
    sx += v * heap.position[i][0];
    sy += v * heap.position[i][1];
    sv += v;
  }
  out.axis_x = sx / sv;
  out.axis_y = out.geometry == "ridge" ? 0.0 : sy / sv;

  const bool ridge = out.geometry == "ridge";
  const std::size_t nd = ridge ? 2 : p.sectors;
  const double sector = 2.0 * std::numbers::pi / static_cast<double>(nd);
  auto where_xy = [&](double x, double y) {
    const double dx = x - out.axis_x;
    if (ridge) return std::pair<std::size_t, double>{dx < 0.0 ? 0 : 1, std::abs(dx)};
    const double dy = y - out.axis_y;
    double az = std::atan2(dy, dx);
    if (az < 0.0) az += 2.0 * std::numbers::pi;
    const std::size_t k = std::min(nd - 1, static_cast<std::size_t>(az / sector));
    return std::pair<std::size_t, double>{k, std::hypot(dx, dy)};
  };
  auto where = [&](std::size_t i) { return where_xy(heap.position[i][0], heap.position[i][1]); };
  double reach = 0.0;
  for (std::size_t i : kept) reach = std::max(reach, where(i).second);
  const std::size_t nb = static_cast<std::size_t>(reach / w) + 2;  // room for cell centres beyond the last particle

  out.directions.resize(nd);
  for (std::size_t k = 0; k < nd; ++k) {
    DirectionFit& d = out.directions[k];
    if (ridge) {
      d.name = k == 0 ? "-x" : "+x";
      d.azimuth = k == 0 ? std::numbers::pi : 0.0;
    } else {
      const double kd = static_cast<double>(k);
      const double a0 = kd * sector * 180.0 / std::numbers::pi, a1 = (kd + 1.0) * sector * 180.0 / std::numbers::pi;
      d.name = "sector " + std::to_string(k) + " (" + schema::general(a0, 4) + "-" + schema::general(a1, 4) + " deg)";
      d.azimuth = (kd + 0.5) * sector;
    }
    d.r.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) d.r[b] = (static_cast<double>(b) + 0.5) * w;
    d.height.assign(nb, kNaN);
    d.count.assign(nb, 0);
  }
  // The free surface: the highest particle top in each cell of a square grid of the bin
  // width (periodic along y for a ridge), averaged over the cells whose centres fall in a
  // direction's bin. The mean over cells, not the highest of the bin, so that a direction
  // whose slope varies across its sector gives the sector's mean slope, not its shallowest.
  double x0 = heap.position[kept.front()][0], x1 = x0, y0 = heap.position[kept.front()][1], y1 = y0;
  for (std::size_t i : kept) {
    x0 = std::min(x0, heap.position[i][0]);
    x1 = std::max(x1, heap.position[i][0]);
    y0 = std::min(y0, heap.position[i][1]);
    y1 = std::max(y1, heap.position[i][1]);
  }
  if (ridge) y0 = 0.0;
  const std::size_t nx = static_cast<std::size_t>((x1 - x0) / w) + 1;
  const std::size_t ny = ridge ? std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(heap.period_y / w)))
                               : static_cast<std::size_t>((y1 - y0) / w) + 1;
  const double wy = ridge ? heap.period_y / static_cast<double>(ny) : w;
  // Only the occupied cells, in cell order (the sums below then run in one fixed order): a
  // grain rolled far out over the base must not cost a grid as large as its distance.
  struct Cell {
    double top = 0.0;
    std::size_t count = 0;
  };
  std::map<std::size_t, Cell> occupied;
  for (std::size_t i : kept) {
    const std::size_t cx = std::min(nx - 1, static_cast<std::size_t>((heap.position[i][0] - x0) / w));
    double y = heap.position[i][1] - y0;
    if (ridge) y -= heap.period_y * std::floor(y / heap.period_y);
    const std::size_t cy = std::min(ny - 1, static_cast<std::size_t>(y / wy));
    Cell& c = occupied[cy * nx + cx];
    c.top = c.count == 0 ? top(i) : std::max(c.top, top(i));
    ++c.count;
  }
  std::vector<std::vector<double>> sum(nd, std::vector<double>(nb, 0.0));
  std::vector<std::vector<std::size_t>> cells(nd, std::vector<std::size_t>(nb, 0));
  for (const auto& [c, cell] : occupied) {
    const std::size_t cx = c % nx, cy = c / nx;
    const auto [k, rho] = where_xy(x0 + (static_cast<double>(cx) + 0.5) * w, y0 + (static_cast<double>(cy) + 0.5) * wy);
    const std::size_t b = std::min(nb - 1, static_cast<std::size_t>(rho / w));
    sum[k][b] += cell.top;
    ++cells[k][b];
    out.directions[k].count[b] += cell.count;
  }
  for (std::size_t k = 0; k < nd; ++k)
    for (std::size_t b = 0; b < nb; ++b)
      if (cells[k][b] > 0) out.directions[k].height[b] = sum[k][b] / static_cast<double>(cells[k][b]);

  std::vector<double> angles, spans, px, py;
  double radius_sum = 0.0;
  for (DirectionFit& d : out.directions) {
    fit_direction(d, H, p);
    if (!d.fitted) continue;
    angles.push_back(d.angle);
    spans.push_back((d.r_max - d.r_min) / d50);
    radius_sum += d.base_radius;
    for (std::size_t b = d.first_bin, used = 0; used < d.bins; ++b) {
      if (!std::isfinite(d.height[b])) continue;
      px.push_back(d.r[b]);
      py.push_back(d.height[b]);
      ++used;
    }
  }
  out.fitted_directions = angles.size();
  if (angles.empty()) {
    std::string why = out.directions.front().why_not;
    throw Error(heap.source + ": heap too small to fit: it is " + schema::general(H, 3) + " m high (" + schema::general(H / d50, 3) +
                " median diameters of " + schema::general(d50, 3) + " m) over " + std::to_string(nb) + " bins of " + schema::general(w, 3) +
                " m, and no direction's slope could be fitted (" + out.directions.front().name + ": " + why + ")");
  }
  const double n = static_cast<double>(angles.size());
  out.angle_mean = std::accumulate(angles.begin(), angles.end(), 0.0) / n;
  double ss = 0.0;
  for (double a : angles) ss += (a - out.angle_mean) * (a - out.angle_mean);
  out.angle_spread = angles.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  out.angle_sem = out.angle_spread / std::sqrt(n);
  out.base_radius = radius_sum / n;
  out.fit_span_diameters = median_of(spans);
  const Line pooled = least_squares(px, py);
  out.r_squared = pooled.r_squared;
  if (out.fitted_directions < nd)
    out.notes.push_back(std::to_string(nd - out.fitted_directions) + " of " + std::to_string(nd) +
                        " directions could not be fitted (see angle_by_direction)");
  if (out.fit_span_diameters < 15.0)
    out.notes.push_back("the fitted slope spans " + schema::general(out.fit_span_diameters, 3) +
                        " median particle diameters, fewer than the 15 a repose test should have");

  // The core's solid fraction.
  const double rc = 0.5 * out.base_radius;
  const double hc = pooled.intercept + pooled.slope * rc - kCoreSkin * d50;
  if (rc < 2.0 * d50 || hc < 2.0 * d50) {
    out.notes.push_back("no solid fraction: the core under the slope (radius " + schema::general(rc, 3) + " m, height " + schema::general(hc, 3) +
                        " m) is less than two particles across");
  } else {
    double vp = 0.0;
    for (std::size_t i : kept) {
      if (where(i).second >= rc || heap.position[i][2] - out.base_z >= hc) continue;
      vp += 4.0 / 3.0 * std::numbers::pi * std::pow(heap.radius[i], 3);
      ++out.core_particles;
    }
    const double vc = ridge ? 2.0 * rc * heap.period_y * hc : std::numbers::pi * rc * rc * hc;
    out.core_radius = rc;
    out.core_height = hc;
    out.solid_fraction = vp / vc;
    if (p.particle_density > 0.0) out.bulk_density = *out.solid_fraction * p.particle_density;
  }
  return out;
}

}  // namespace jam::repose
