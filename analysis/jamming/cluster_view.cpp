#include "analysis/jamming/cluster_view.hpp"
#include "sim/schema/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace jam::jamming {

namespace {

using schema::fixed;

// The side window around the blade edge, in multiples of the gap.
constexpr double window_behind = 2.5, window_ahead = 3.5, window_above = 2.5;

}  // namespace

std::vector<ClusterView> cluster_views(const dump::Dump& dump, const JammingAnalysis& a, std::size_t max_views) {
  std::vector<ClusterView> out;
  const dump::Parameters& p = a.case_parameters;
  if (!a.blade || dump.particle_frame_count() == 0 || !p.blade_thickness) return out;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < a.events.size(); ++i)
    if (a.events[i].clusters && !a.events[i].clusters->empty()) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return a.events[i].event.peak_force > a.events[j].event.peak_force;
  });
  if (order.size() > max_views) order.resize(max_views);

  for (const std::size_t e : order) {
    const auto& clusters = *a.events[e].clusters;
    const std::size_t best = 0;  // the primary chain (network::primary_first)
    const network::JammedCluster& c = clusters[best];
    const dump::ParticleFrame f = dump.read_particle_frame(dump.nearest_particle_frame(c.time));
    ClusterView v;
    v.event = e;
    v.cluster = best;
    v.time = f.time;
    v.blade_front_x = a.blade->front_x(f.time);
    v.blade_thickness = *p.blade_thickness;
    v.blade_bottom_z = a.blade->bottom_z_at(f.time);
    v.base_top_z = p.base_top_z ? *p.base_top_z : c.base_point[2];
    const double gap = std::max(v.blade_bottom_z - v.base_top_z, 1e-9);
    const double period = f.period[1];

    // The chain's particles, their y unwrapped around the first one.
    std::vector<std::size_t> chain;
    for (const auto id : c.particle_ids) {
      const auto it = std::find(f.id.begin(), f.id.end(), id);
      if (it != f.id.end()) chain.push_back(static_cast<std::size_t>(it - f.id.begin()));
    }
    if (chain.empty()) continue;
    const double y_ref = f.position[chain.front()][1];
    auto unwrap = [&](double y) {
      if (period <= 0.0) return y;
      return y - period * std::round((y - y_ref) / period);
    };
    v.y_min = 1e300;
    v.y_max = -1e300;
    for (const std::size_t i : chain) {
      const double y = unwrap(f.position[i][1]);
      v.y_min = std::min(v.y_min, y - f.radius[i]);
      v.y_max = std::max(v.y_max, y + f.radius[i]);
    }
    // A chain under the blade's rear part (a thick blade) would fall off the left of
    // a window fixed to the front edge: the window keeps its width and slides.
    double chain_lo = 1e300, chain_hi = -1e300;
    for (const std::size_t i : chain) {
      chain_lo = std::min(chain_lo, f.position[i][0] - f.radius[i]);
      chain_hi = std::max(chain_hi, f.position[i][0] + f.radius[i]);
    }
    const double width = (window_behind + window_ahead) * gap;
    double x_lo = v.blade_front_x - window_behind * gap;
    x_lo = std::min(x_lo, chain_lo - 0.5 * gap);
    x_lo = std::max(x_lo, chain_hi + 0.5 * gap - width);
    const double x_hi = x_lo + width;
    v.x_lo = x_lo;
    v.x_hi = x_hi;
    const double z_hi = v.base_top_z + window_above * gap;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto& q = f.position[i];
      const double y = unwrap(q[1]), r = f.radius[i];
      const bool mine = std::find(chain.begin(), chain.end(), i) != chain.end();
      if (!mine && (y + r < v.y_min || y - r > v.y_max)) continue;
      if (q[0] + r < x_lo || q[0] - r > x_hi || q[2] - r > z_hi) continue;
      v.x.push_back(q[0]);
      v.z.push_back(q[2]);
      v.r.push_back(r);
      v.in_chain.push_back(mine);
    }
    out.push_back(std::move(v));
  }
  return out;
}

plot::Figure cluster_figure(const JammingAnalysis& a, const std::vector<ClusterView>& views, int width) {
  using namespace plot;
  if (views.empty()) throw std::invalid_argument("cluster_figure: no cluster to draw");
  constexpr double mm = 1e3, um = 1e6;
  const int plot_w = width - 110;
  int height = 40;
  std::vector<int> panel_h;
  // Equal scales: the window is (behind + ahead) gaps wide and (above + 0.3) high.
  const double aspect = (window_above + 0.3) / (window_behind + window_ahead);
  for (std::size_t k = 0; k < views.size(); ++k) {
    panel_h.push_back(std::max(120, static_cast<int>(plot_w * aspect)));
    height += panel_h.back() + 90;
  }
  Figure fig(width, height);
  fig.title("Jammed clusters seen from the side (slab of y around the chain): chain in vermillion");
  for (std::size_t k = 0; k < views.size(); ++k) {
    const ClusterView& v = views[k];
    const EventAnalysis& ev = a.events[v.event];
    const network::JammedCluster& c = (*ev.clusters)[v.cluster];
    const double gap = v.blade_bottom_z - v.base_top_z;
    Axes& ax = fig.add_axes(panel_h[k]);
    const double x0 = v.x_lo, x1 = v.x_hi;
    const double z0 = v.base_top_z - 0.3 * gap, z1 = v.base_top_z + window_above * gap;
    ax.box(x0 * mm, z0 * mm, x1 * mm, v.base_top_z * mm, {palette::grey, 0.5, std::nullopt});
    ax.box((v.blade_front_x - v.blade_thickness) * mm, v.blade_bottom_z * mm, v.blade_front_x * mm, z1 * mm,
           {palette::blue, 0.35, palette::blue});
    std::vector<double> bx, bz, br, cx, cz, cr;
    for (std::size_t i = 0; i < v.x.size(); ++i) {
      auto& X = v.in_chain[i] ? cx : bx;
      auto& Z = v.in_chain[i] ? cz : bz;
      auto& R = v.in_chain[i] ? cr : br;
      X.push_back(v.x[i] * mm);
      Z.push_back(v.z[i] * mm);
      R.push_back(v.r[i] * mm);
    }
    ax.circles(bx, bz, br, {palette::light_grey, 0.9, palette::grey});
    ax.circles(cx, cz, cr, {palette::vermillion, 0.95, palette::black});
    ax.xlim(x0 * mm, x1 * mm).ylim(z0 * mm, z1 * mm).grid(false);
    ax.xlabel("x [mm]").ylabel("z [mm]");
    std::string ids;
    for (auto id : c.particle_ids) ids += (ids.empty() ? "" : " ") + std::to_string(id);
    ax.title(std::string(signal::to_string(ev.event.jam_class)) + " jam at " + fixed(ev.event.t_peak, 4) +
             " s (peak " + fixed(ev.event.peak_force * 1e3, 1) + " mN): chain " + ids + ", d_max/d_min " +
             fixed(c.size_ratio, 2) + ", d_max/gap " + fixed(c.largest_to_gap, 2) + ", " +
             fixed(c.angle_from_vertical_deg, 0) + " deg from vertical" + (c.persistent ? ", persistent" : "") +
             "; gap " + fixed(gap * um, 0) + " µm");
  }
  return fig;
}

}  // namespace jam::jamming
