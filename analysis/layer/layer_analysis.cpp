#include "analysis/layer/layer_analysis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "analysis/layer/packing.hpp"
#include "sim/schema/io_message.hpp"
#include "sim/schema/layer_criterion.hpp"
#include "sim/schema/schema.hpp"

namespace jam::layer {

namespace {

using schema::number_text;

std::string mm(double v) { return number_text(v * 1e3) + " mm"; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_particles(const dump::Dump& d, const dump::ParticleFrame& f) {
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double r = f.radius[i];
    if (!(r > 0.0) || !std::isfinite(r)) {
      throw IoError(d.path() + ": " + schema::radius + ": expected a finite radius > 0, got " + number_text(r) +
                    " for particle id " + std::to_string(f.id[i]) + " (slot " + std::to_string(f.slot[i]) + ")");
    }
    for (double c : f.position[i]) {
      if (!std::isfinite(c)) {
        throw IoError(d.path() + ": " + schema::position + "/value: expected finite positions, got " + number_text(c) +
                      " for particle id " + std::to_string(f.id[i]) + " in frame " + std::to_string(f.index));
      }
    }
  }
}

std::vector<double> diameters_of(const std::vector<LayerParticle>& ps, const Region& region) {
  std::vector<double> d;
  for (const auto& p : ps)
    if (p.x >= region.x_min && p.x <= region.x_max) d.push_back(2.0 * p.r);
  return d;
}

// The measures' settings from the parameters, or from the layer itself (documented in
// layer_analysis.hpp); none when no diameter is known to size the pixel and the cells by.
std::optional<LayerMeasures> measures_of(const LayerAnalysis& a, const LayerParams& params,
                                         std::vector<std::string>& notes) {
  const std::optional<double> d_small = a.d10 ? a.d10 : a.heap_d10;
  const std::optional<double> d_large = a.heap_d90 ? a.heap_d90 : a.d90;
  if (!params.measure_pixel && !d_small) return std::nullopt;
  if (!params.packing_cell && !d_large) return std::nullopt;
  MeasureSettings s;
  s.base_top_z = a.base_top_z;
  s.bin = a.profile_bin;
  s.heap_d50 = a.heap_d50;
  if (a.heap_particles > 0) {
    s.classes = a.classes;
    for (const SizeClassRow& c : a.class_counts)
      s.heap_share.push_back(static_cast<double>(c.heap) / static_cast<double>(a.heap_particles));
  }
  s.cell = params.packing_cell ? *params.packing_cell : 2.0 * *d_large;
  if (params.packing_height) {
    s.height = *params.packing_height;
  } else if (a.cut_z) {
    s.height = *a.cut_z - a.base_top_z;
  } else {
    s.height = 2.0 * *d_large;
    notes.push_back("layer measures: no height cut, so the packing field counts volume up to 2 x D90 = " +
                    number_text(s.height) + " m above the base top");
  }
  constexpr double max_pixels = 2e6;  // 3 doubles a pixel: 48 MB at most
  s.pixel = params.measure_pixel ? *params.measure_pixel : *d_small / 16.0;
  if (!params.measure_pixel && a.region.area() / (s.pixel * s.pixel) > max_pixels) {
    s.pixel = std::sqrt(a.region.area() / max_pixels);
    notes.push_back("layer measures: the default pixel (D10/16) would give more than 2e6 pixels; enlarged to " +
                    number_text(s.pixel) + " m");
  }
  std::vector<Sphere> spheres;
  spheres.reserve(a.particles.size());
  for (const LayerParticle& p : a.particles) spheres.push_back({p.x, p.y, p.z, p.r});
  return layer_measures(spheres, a.region, s);
}

}  // namespace

std::optional<LayerAnalysis> analyse_layer(const dump::Dump& dump, const LayerParams& params,
                                           std::vector<std::string>& notes) {
  if (params.pixel_size && !(*params.pixel_size > 0.0))
    throw std::invalid_argument("layer.pixel_size: expected > 0, got " + number_text(*params.pixel_size));
  if (params.profile_bin && !(*params.profile_bin > 0.0))
    throw std::invalid_argument("layer.profile_bin: expected > 0, got " + number_text(*params.profile_bin));
  if (params.height_cut && !(*params.height_cut > 0.0))
    throw std::invalid_argument("layer.height_cut: expected > 0, got " + number_text(*params.height_cut));

  const std::size_t frames = dump.particle_frame_count();
  if (frames == 0) {
    notes.emplace_back("the dump has no particle frame: no layer analysis (layer.* are null)");
    return std::nullopt;
  }
  const dump::Parameters& p = dump.parameters();
  LayerAnalysis a;

  // ---------------------------------------------------------------- frame and region
  std::size_t k = frames - 1;
  if (params.frame >= 0) {
    if (static_cast<std::size_t>(params.frame) >= frames) {
      throw IoError(dump.path() + ": " + schema::position + ": layer.frame " + std::to_string(params.frame) +
                    " asked, the dump has " + std::to_string(frames) + " particle frames");
    }
    k = static_cast<std::size_t>(params.frame);
  } else if (params.frame != -1) {
    throw std::invalid_argument("layer.frame: expected a frame index >= 0 or -1 (the last), got " +
                                std::to_string(params.frame));
  }
  const dump::ParticleFrame f = dump.read_particle_frame(k);
  check_particles(dump, f);
  a.frame = k;
  a.time = f.time;

  const bool user_region = params.x_min.has_value() || params.x_max.has_value();
  const std::optional<double> x_min = params.x_min ? params.x_min : p.layer_x_min;
  const std::optional<double> x_max = params.x_max ? params.x_max : p.layer_x_max;
  a.region_source = user_region ? "command line" : "parameters";
  if (!x_min || !x_max) {
    notes.emplace_back(std::string("no layer region: /parameters lacks ") +
                       (!x_min ? "layer_x_min" : "layer_x_max") +
                       " (give --layer-x-min and --layer-x-max): layer.* are null");
    return std::nullopt;
  }
  const double box_lo = f.box_origin[0], box_hi = f.box_origin[0] + f.box_edges[0];
  auto region_problem = [&]() -> std::string {
    if (!(*x_max > *x_min)) return "expected x_min < x_max";
    if (*x_min < box_lo - 1e-12 * std::abs(box_lo) || *x_max > box_hi + 1e-12 * std::abs(box_hi))
      return "it lies outside the domain x = [" + mm(box_lo) + ", " + mm(box_hi) + "]";
    return {};
  };
  if (const std::string problem = region_problem(); !problem.empty()) {
    const std::string what = "layer region x = [" + mm(*x_min) + ", " + mm(*x_max) + "] (" +
                             (user_region ? "from layer.x_min/x_max" : "from /parameters layer_x_min, layer_x_max") +
                             "): " + problem;
    if (user_region) throw IoError(dump.path() + ": " + what);
    notes.push_back(what + ": no layer analysis (layer.* are null)");
    return std::nullopt;
  }
  a.region.x_min = *x_min;
  a.region.x_max = *x_max;
  a.region.y_min = f.box_origin[1];
  a.region.periodic_y = f.period[1] > 0.0;
  a.region.width = a.region.periodic_y ? f.period[1] : f.box_edges[1];
  if (!(a.region.width > 0.0)) {
    notes.emplace_back("the box has no extent along y: no layer analysis (layer.* are null)");
    return std::nullopt;
  }
  if (!a.region.periodic_y) notes.emplace_back("y is not periodic in this dump: no periodic images on the layer");

  // ---------------------------------------------------------------- heights
  if (p.base_top_z) {
    a.base_top_z = *p.base_top_z;
  } else {
    double lo = 1e300;
    for (std::size_t i = 0; i < f.size(); ++i) lo = std::min(lo, f.position[i][2] - f.radius[i]);
    a.base_top_z = f.size() ? lo : 0.0;
    notes.push_back("/parameters lacks base_top_z: the base top is taken as the lowest particle bottom, z = " +
                    number_text(a.base_top_z) + " m");
  }
  if (params.height_cut) {
    a.cut_z = a.base_top_z + *params.height_cut;
  } else if (p.gap_height) {
    a.cut_z = a.base_top_z + *p.gap_height;
  } else {
    notes.emplace_back("/parameters lacks gap_height and no layer.height_cut was given: every particle over the "
                       "region counts as layer, whatever its height");
  }

  // ---------------------------------------------------------------- the layer particles
  for (std::size_t i = 0; i < f.size(); ++i) {
    const LayerParticle lp{f.id[i], f.position[i][0], f.position[i][1], f.position[i][2], f.radius[i]};
    if (lp.x + lp.r <= a.region.x_min || lp.x - lp.r >= a.region.x_max) continue;
    const bool centre_in = lp.x >= a.region.x_min && lp.x <= a.region.x_max;
    if (a.cut_z && !schema::in_spread_layer(lp.z, lp.r, *a.cut_z)) {
      if (centre_in) ++a.above_cut;
      continue;
    }
    a.particles.push_back(lp);
    if (centre_in) ++a.particle_count;
  }
  std::vector<Disc> discs;
  std::vector<double> xs, rs;
  for (const auto& lp : a.particles) {
    discs.push_back({lp.x, lp.y, lp.r});
    xs.push_back(lp.x);
    rs.push_back(lp.r);
  }

  // ---------------------------------------------------------------- sizes
  const dump::ParticleFrame heap = k == 0 ? f : dump.read_particle_frame(0);
  if (k != 0) check_particles(dump, heap);
  std::vector<double> heap_d;
  for (double r : heap.radius) heap_d.push_back(2.0 * r);
  a.heap_particles = heap_d.size();
  a.heap_d10 = number_percentile(heap_d, 0.1);
  a.heap_d50 = number_percentile(heap_d, 0.5);
  a.heap_d90 = number_percentile(heap_d, 0.9);
  a.heap_d_max = number_percentile(heap_d, 1.0);
  const std::vector<double> layer_d = diameters_of(a.particles, a.region);
  a.d10 = number_percentile(layer_d, 0.1);
  a.d50 = number_percentile(layer_d, 0.5);
  a.d90 = number_percentile(layer_d, 0.9);
  a.d_max = number_percentile(layer_d, 1.0);
  if (layer_d.empty()) {
    notes.push_back("no particle on the layer region x = [" + mm(a.region.x_min) + ", " + mm(a.region.x_max) +
                    "]: it is 100 % empty; layer d10/d50/d90/d_max are null");
  }
  if (!heap_d.empty()) {
    a.classes = size_classes(heap_d);
    const auto hc = a.classes.counts(heap_d), lc = a.classes.counts(layer_d);
    for (std::size_t c = 0; c < a.classes.size(); ++c) {
      a.class_counts.push_back({a.classes.diameter[c], hc[c], lc[c]});
      if (lc[c] > 0) a.largest_class_in_layer = a.classes.diameter[c];
    }
  }

  // ---------------------------------------------------------------- image and patches
  const auto t_image = std::chrono::steady_clock::now();
  const std::optional<double> d_ref = a.d10 ? a.d10 : a.heap_d10;
  if (params.pixel_size) {
    a.pixel_size = *params.pixel_size;
  } else {
    a.pixel_size = d_ref ? *d_ref / 25.0 : a.region.width / 500.0;
    const double pixels = a.region.area() / (a.pixel_size * a.pixel_size);
    if (pixels > static_cast<double>(params.max_pixels)) {
      const double enlarged = std::sqrt(a.region.area() / static_cast<double>(params.max_pixels));
      notes.push_back("layer image: the default pixel " + number_text(a.pixel_size) + " m (D10/25) would give " +
                      number_text(pixels) + " pixels; enlarged to " + number_text(enlarged) + " m to stay within " +
                      std::to_string(params.max_pixels));
      a.pixel_size = enlarged;
    }
  }
  a.raster = rasterize(discs, a.region, a.pixel_size, std::max<std::size_t>(params.max_pixels, 1) * 4);
  a.patches = find_empty_patches(a.raster);
  std::vector<std::pair<std::string, double>> disc_areas;
  for (const auto& [name, d] : {std::pair{"D10 disc", a.d10}, std::pair{"D50 disc", a.d50}, std::pair{"D90 disc", a.d90}})
    if (d) disc_areas.emplace_back(name, 0.25 * std::numbers::pi * *d * *d);
  a.patch_stats = patch_statistics(a.patches, a.region.length(), disc_areas);
  if (a.d10) a.patches_larger_than_d10_disc = a.patch_stats.exceedance.front().count;  // the D10 disc comes first
  a.column_empty.assign(static_cast<std::size_t>(a.raster.nx), 0.0);
  for (int j = 0; j < a.raster.ny; ++j)
    for (int i = 0; i < a.raster.nx; ++i)
      a.column_empty[static_cast<std::size_t>(i)] += a.raster.covered[a.raster.index(i, j)] ? 0.0 : 1.0;
  for (double& c : a.column_empty) c /= a.raster.ny;
  a.image_seconds = seconds_since(t_image);

  const auto t_exact = std::chrono::steady_clock::now();
  a.exact = exact_coverage(discs, a.region);
  a.exact_seconds = seconds_since(t_exact);

  // ---------------------------------------------------------------- packing and profile
  a.phi = volume_per_area(xs, rs, a.region.x_min, a.region.x_max, a.region.width);
  const std::optional<double> bin_ref = a.heap_d90 ? a.heap_d90 : a.d90;
  const double bin = params.profile_bin ? *params.profile_bin : (bin_ref ? *bin_ref : a.region.length() / 20.0);
  const auto bins = static_cast<std::size_t>(std::max(1.0, std::round(a.region.length() / bin)));
  a.profile_bin = a.region.length() / static_cast<double>(bins);
  std::vector<double> edges(bins + 1);
  for (std::size_t b = 0; b <= bins; ++b) edges[b] = a.region.x_min + a.profile_bin * static_cast<double>(b);
  edges.back() = a.region.x_max;
  a.profile_phi = volume_per_area_profile(xs, rs, edges, a.region.width);
  a.profile_empty.assign(bins, 0.0);
  std::vector<std::size_t> columns(bins, 0);
  for (int i = 0; i < a.raster.nx; ++i) {
    const auto b = std::min(bins - 1, static_cast<std::size_t>((a.raster.x_of(i) - a.region.x_min) / a.profile_bin));
    a.profile_empty[b] += a.column_empty[static_cast<std::size_t>(i)];
    ++columns[b];
  }
  for (std::size_t b = 0; b < bins; ++b) {
    a.profile_x.push_back(0.5 * (edges[b] + edges[b + 1]));
    // A bin narrower than a pixel column gets none: it is empty as its neighbour says.
    a.profile_empty[b] = columns[b] ? a.profile_empty[b] / static_cast<double>(columns[b])
                                    : (b > 0 ? a.profile_empty[b - 1] : a.patches.empty_fraction);
  }

  // ---------------------------------------------------------------- layer-quality measures
  a.measures = measures_of(a, params, notes);
  return a;
}

}  // namespace jam::layer
