#include "analysis/layer/layer_outputs.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/layer/layer_render.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::layer {

using nlohmann::json;

namespace {

using schema::number_text;

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json class_trend_json(const std::vector<ClassTrend>& trend) {
  json out = json::array();
  for (const ClassTrend& t : trend)
    out.push_back({{"diameter", t.diameter},
                   {"heap_share", t.heap_share},
                   {"layer_count", t.layer_count},
                   {"ratio", opt(t.ratio)},
                   {"ratio_slope", opt(t.ratio_slope)}});
  return out;
}

json laguerre_json(const LaguerrePacking& l) {
  return {{"slab", {l.base_top_z, l.base_top_z + l.height}},
          {"cells", l.cells.size()},
          {"outside_slab", l.outside_slab},
          {"at_region_ends", l.at_region_ends},
          {"hidden", l.hidden},
          {"mean", opt(l.mean)},
          {"sd", opt(l.sd)},
          {"p10", opt(l.p10)},
          {"p50", opt(l.p50)},
          {"p90", opt(l.p90)},
          {"global", opt(l.global)},
          {"file", "layer_laguerre.csv"}};
}

json measures_json(const std::optional<LayerMeasures>& m) {
  if (!m) return nullptr;
  const PackingField& f = m->packing;
  const SurfaceHeight& h = m->surface;
  double depth = 0.0;
  for (double d : m->depth.depth) depth += d;
  if (!m->depth.depth.empty()) depth /= static_cast<double>(m->depth.depth.size());
  return {{"pixel", m->settings.pixel},
          {"packing",
           {{"cell", {f.cell_x, f.cell_y}},
            {"height", f.height},
            {"cells", {f.nx, f.ny}},
            {"mean", f.mean},
            {"sd", f.sd},
            {"cv", std::isfinite(f.cv) ? json(f.cv) : json(nullptr)},
            {"file", "layer_packing.csv"}}},
          {"surface",
           {{"mean_height", h.mean}, {"sa", h.sa}, {"sq", h.sq}, {"sz", h.sz}, {"file", "layer_surface_profile.csv"}}},
          {"effective_depth",
           {{"mean", depth}, {"dominant_wavelength", opt(m->depth.dominant_wavelength)}, {"file", "layer_depth_spectrum.csv"}}},
          {"laguerre", laguerre_json(m->laguerre)},
          {"segregation",
           {{"bin", m->settings.bin},
            {"coarse_above", opt(m->settings.heap_d50)},
            {"file", "layer_segregation.csv"},
            {"class_ratio_file", "layer_class_ratio.csv"},
            {"classes", class_trend_json(m->class_trend)}}}};
}

}  // namespace

json layer_json(const std::optional<LayerAnalysis>& la) {
  json j = json::object();
  for (const char* k : {"x_min", "x_max", "width", "empty_area_fraction", "empty_area_fraction_exact",
                        "patch_count", "particle_count", "phi", "d10", "d50", "d90", "d_max", "heap_d50",
                        "heap_d90"})
    j[k] = nullptr;
  if (!la) return j;
  const LayerAnalysis& a = *la;
  const double image = a.patches.empty_fraction, exact = a.exact.empty_fraction;
  j["x_min"] = a.region.x_min;
  j["x_max"] = a.region.x_max;
  j["width"] = a.region.width;
  j["empty_area_fraction"] = image;
  j["empty_area_fraction_exact"] = exact;
  j["patch_count"] = a.patches.patches.size();
  j["particle_count"] = a.particle_count;
  j["phi"] = a.phi;
  j["d10"] = opt(a.d10);
  j["d50"] = opt(a.d50);
  j["d90"] = opt(a.d90);
  j["d_max"] = opt(a.d_max);
  j["heap_d50"] = opt(a.heap_d50);
  j["heap_d90"] = opt(a.heap_d90);
  // Beyond the required keys:
  j["y_min"] = a.region.y_min;
  j["periodic_y"] = a.region.periodic_y;
  j["region_source"] = a.region_source;
  j["frame"] = a.frame;
  j["time"] = a.time;
  j["base_top_z"] = a.base_top_z;
  j["cut_z"] = opt(a.cut_z);
  j["selection"] =
      "particles with z - r below cut_z (base top + gap height) whose disc reaches the region; "
      "counts and sizes: centre inside the region";
  j["particles_above_cut"] = a.above_cut;
  j["layer_discs"] = a.particles.size();
  j["heap_particles"] = a.heap_particles;
  j["heap_d10"] = opt(a.heap_d10);
  j["heap_d_max"] = opt(a.heap_d_max);
  j["empty_area_fraction_image_minus_exact"] = image - exact;
  j["pixel_size"] = {{"asked", a.pixel_size}, {"x", a.raster.dx}, {"y", a.raster.dy}};
  j["image_size"] = {a.raster.nx, a.raster.ny};
  j["mask"] = {{"file", "layer_mask.png"}, {"size", {a.raster.nx, a.raster.ny}}, {"dx", a.raster.dx}, {"dy", a.raster.dy},
               {"rows", "row j at y_min + (j + 1/2) dy; 255 covered, 0 empty"}};
  // layer_render.png (written with the figures): its pixel, for `jamscope layer-image`.
  const RenderSize render = render_size(a);
  j["render"] = {{"file", "layer_render.png"}, {"pixel_size", render.pixel_size}, {"size", {render.nx, render.ny}}};
  j["patches_larger_than_d10_disc"] = a.patches_larger_than_d10_disc;
  j["largest_patch_area"] = a.patches.patches.empty() ? json(nullptr) : json(a.patches.patches.front().area);
  j["exact_discs"] = a.exact.discs;
  j["exact_hidden_discs"] = a.exact.hidden;
  j["largest_class_in_layer"] = opt(a.largest_class_in_layer);
  j["size_classes_distinct"] = a.classes.distinct;
  json classes = json::array();
  std::size_t heap_total = 0, layer_total = 0;
  for (const auto& c : a.class_counts) {
    heap_total += c.heap;
    layer_total += c.layer;
  }
  for (const auto& c : a.class_counts) {
    classes.push_back({{"diameter", c.diameter},
                       {"heap_count", c.heap},
                       {"layer_count", c.layer},
                       {"heap_fraction", heap_total ? double(c.heap) / double(heap_total) : 0.0},
                       {"layer_fraction", layer_total ? json(double(c.layer) / double(layer_total)) : json(nullptr)}});
  }
  j["size_classes"] = std::move(classes);
  j["profile_bin"] = a.profile_bin;
  j["seconds"] = {{"image_and_patches", a.image_seconds}, {"exact", a.exact_seconds}};
  j["measures"] = measures_json(a.measures);
  json exceedance = json::array();
  for (const PatchExceedance& e : a.patch_stats.exceedance)
    exceedance.push_back({{"threshold", e.name}, {"area", e.area}, {"count", e.count}, {"per_metre", e.per_metre},
                          {"probability_per_mm", e.probability_per_mm}});
  j["patch_statistics"] = {{"count", a.patch_stats.count},
                           {"mean_area", a.patch_stats.mean_area},
                           {"mean_length", a.patch_stats.mean_length},
                           {"mean_width", a.patch_stats.mean_width},
                           {"longest", a.patch_stats.longest},
                           {"at_least", std::move(exceedance)}};
  return j;
}

std::string patches_csv(const LayerAnalysis& a) { return patches_csv(a.patches); }

std::string patches_csv(const PatchMap& patches) {
  std::string out =
      "patch,area,centroid_x,centroid_y,bbox_x_min,bbox_x_max,bbox_y_min,bbox_y_max,aspect,pixels,"
      "wraps_y,touches_x_edge,equivalent_diameter,elongation,orientation\n";
  for (std::size_t k = 0; k < patches.patches.size(); ++k) {
    const Patch& p = patches.patches[k];
    out += std::to_string(k) + "," + number_text(p.area) + "," + number_text(p.centroid_x) + "," + number_text(p.centroid_y) + "," +
           number_text(p.x_min) + "," + number_text(p.x_max) + "," + number_text(p.y_min) + "," + number_text(p.y_max) + "," + number_text(p.aspect) +
           "," + std::to_string(p.pixels) + "," + (p.wraps_y ? "true" : "false") + "," +
           (p.touches_x_edge ? "true" : "false") + "," + number_text(p.equivalent_diameter) + "," + number_text(p.elongation) + "," +
           number_text(p.orientation) + "\n";
  }
  return out;
}

std::string layer_profile_csv(const LayerAnalysis& a) {
  std::string out = "x,x_lo,x_hi,empty_fraction,volume_per_area\n";
  for (std::size_t b = 0; b < a.profile_x.size(); ++b) {
    const double lo = a.region.x_min + a.profile_bin * static_cast<double>(b);
    const double hi = std::min(a.region.x_max, lo + a.profile_bin);
    out += number_text(a.profile_x[b]) + "," + number_text(lo) + "," + number_text(hi) + "," + number_text(a.profile_empty[b]) + "," +
           number_text(a.profile_phi[b]) + "\n";
  }
  return out;
}

std::string layer_columns_csv(const LayerAnalysis& a) {
  std::string out = "x,empty_fraction\n";
  for (std::size_t i = 0; i < a.column_empty.size(); ++i)
    out += number_text(a.region.x_min + (static_cast<double>(i) + 0.5) * a.raster.dx) + "," + number_text(a.column_empty[i]) + "\n";
  return out;
}

std::string size_classes_csv(const LayerAnalysis& a) {
  std::string out = "diameter,heap_count,layer_count\n";
  for (const auto& c : a.class_counts)
    out += number_text(c.diameter) + "," + std::to_string(c.heap) + "," + std::to_string(c.layer) + "\n";
  return out;
}

std::string packing_field_csv(const LayerAnalysis& a) {
  std::string out = "i,j,x,y,solid_fraction\n";
  if (!a.measures) return out;
  const PackingField& f = a.measures->packing;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i)
      out += std::to_string(i) + "," + std::to_string(j) + "," + number_text(a.region.x_min + (i + 0.5) * f.cell_x) + "," +
             number_text(a.region.y_min + (j + 0.5) * f.cell_y) + "," +
             number_text(f.fraction[static_cast<std::size_t>(j) * static_cast<std::size_t>(f.nx) + static_cast<std::size_t>(i)]) +
             "\n";
  return out;
}

std::string surface_profile_csv(const LayerAnalysis& a) {
  std::string out = "x,mean_height,effective_depth\n";
  if (!a.measures) return out;
  const SurfaceHeight& h = a.measures->surface;
  for (std::size_t i = 0; i < h.profile_x.size(); ++i)
    out += number_text(h.profile_x[i]) + "," + number_text(h.profile_mean[i]) + "," +
           number_text(a.measures->depth.depth[i]) + "\n";
  return out;
}

std::string depth_spectrum_csv(const LayerAnalysis& a) {
  std::string out = "wavelength,power\n";
  if (!a.measures) return out;
  const DepthSpectrum& d = a.measures->depth;
  for (std::size_t k = 0; k < d.wavelength.size(); ++k) out += number_text(d.wavelength[k]) + "," + number_text(d.power[k]) + "\n";
  return out;
}

std::string segregation_csv(const LayerAnalysis& a) {
  std::string out = "x,x_lo,x_hi,count,d50,coarse_fraction\n";
  if (!a.measures) return out;
  const auto cell = [](const std::optional<double>& v) { return v ? number_text(*v) : std::string(); };
  for (const SegregationRow& r : a.measures->segregation)
    out += number_text(r.x) + "," + number_text(r.x_lo) + "," + number_text(r.x_hi) + "," + std::to_string(r.count) + "," +
           cell(r.d50) + "," + cell(r.coarse_fraction) + "\n";
  return out;
}

std::string class_ratio_csv(const LayerAnalysis& a) {
  std::string out = "x,x_lo,x_hi,class_diameter,heap_share,bin_count,class_count,ratio\n";
  if (!a.measures) return out;
  const LayerMeasures& m = *a.measures;
  for (const SegregationRow& r : m.segregation)
    for (std::size_t c = 0; c < r.class_count.size(); ++c)
      out += number_text(r.x) + "," + number_text(r.x_lo) + "," + number_text(r.x_hi) + "," +
             number_text(m.settings.classes.diameter[c]) + "," + number_text(m.settings.heap_share[c]) + "," +
             std::to_string(r.count) + "," + std::to_string(r.class_count[c]) + "," +
             (r.class_ratio[c] ? number_text(*r.class_ratio[c]) : std::string()) + "\n";
  return out;
}

std::string laguerre_csv(const LayerAnalysis& a) {
  std::string out = "id,x,y,z,radius,cell_volume,solid_volume,local_packing\n";
  if (!a.measures) return out;
  for (const LaguerreCell& c : a.measures->laguerre.cells) {
    const LayerParticle& p = a.particles[c.sphere];
    out += std::to_string(p.id) + "," + number_text(p.x) + "," + number_text(p.y) + "," + number_text(p.z) + "," +
           number_text(p.r) + "," + number_text(c.cell_volume) + "," + number_text(c.solid_volume) + "," +
           number_text(c.local_packing) + "\n";
  }
  return out;
}

}  // namespace jam::layer
