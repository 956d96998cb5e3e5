#include "analysis/pool/jam_windows_2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/layer/coverage_png.hpp"
#include "analysis/stats/statistics.hpp"

namespace jam::pool {

using namespace stats;

EmptyField EmptyField::from_empty(int nx, int ny, bool periodic_y, const std::vector<std::uint8_t>& empty) {
  if (nx < 1 || ny < 1 || empty.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny))
    throw std::invalid_argument("EmptyField: expected nx * ny mask values");
  EmptyField f;
  f.nx = nx;
  f.ny = ny;
  f.periodic_y = periodic_y;
  const auto w = static_cast<std::size_t>(nx) + 1;
  f.sat.assign(w * (static_cast<std::size_t>(ny) + 1), 0);
  for (int j = 0; j < ny; ++j) {
    std::uint32_t row = 0;
    for (int i = 0; i < nx; ++i) {
      row += empty[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)] ? 1u : 0u;
      f.sat[(static_cast<std::size_t>(j) + 1) * w + static_cast<std::size_t>(i) + 1] =
          f.sat[static_cast<std::size_t>(j) * w + static_cast<std::size_t>(i) + 1] + row;
    }
  }
  f.total = f.sat.back();
  return f;
}

std::uint64_t EmptyField::count(int i0, int i1, int j0, int j1) const {
  const auto w = static_cast<std::size_t>(nx) + 1;
  const auto at = [&](int i, int j) { return static_cast<std::uint64_t>(sat[static_cast<std::size_t>(j) * w + static_cast<std::size_t>(i)]); };
  return at(i1, j1) + at(i0, j0) - at(i0, j1) - at(i1, j0);
}

namespace {

struct Rect {
  int i0, i1, j0, j1;  // inside the image, half open
};

// A window on the torus as at most four rectangles inside the image.
void split(const EmptyField& f, const PixelWindow& w, std::vector<Rect>& out) {
  if (w.cols <= 0 || w.rows <= 0) return;  // left out of this placement
  const int cols = std::min(w.cols, f.nx), rows = std::min(w.rows, f.ny);
  const int i0 = ((w.i0 % f.nx) + f.nx) % f.nx;
  int xs[2][2] = {{i0, std::min(f.nx, i0 + cols)}, {0, std::max(0, i0 + cols - f.nx)}};
  int ys[2][2];
  if (rows >= f.ny) {
    ys[0][0] = 0;
    ys[0][1] = f.ny;
    ys[1][0] = ys[1][1] = 0;
  } else if (f.periodic_y) {
    const int j0 = ((w.j0 % f.ny) + f.ny) % f.ny;
    ys[0][0] = j0;
    ys[0][1] = std::min(f.ny, j0 + rows);
    ys[1][0] = 0;
    ys[1][1] = std::max(0, j0 + rows - f.ny);
  } else {
    ys[0][0] = std::clamp(w.j0, 0, f.ny);
    ys[0][1] = std::clamp(w.j0 + rows, 0, f.ny);
    ys[1][0] = ys[1][1] = 0;
  }
  for (const auto& x : xs)
    for (const auto& y : ys)
      if (x[1] > x[0] && y[1] > y[0]) out.push_back({x[0], x[1], y[0], y[1]});
}

}  // namespace

std::optional<std::pair<double, double>> inside_outside_2d(const EmptyField& f, std::span<const PixelWindow> windows) {
  std::vector<Rect> rects;
  rects.reserve(4 * windows.size());
  for (const PixelWindow& w : windows) split(f, w, rects);
  if (rects.empty()) return std::nullopt;
  // Sweep the slabs between the rectangles' x edges; in each, merge the y
  // intervals of the rectangles that span it: the union, counted once.
  std::vector<int> xs;
  xs.reserve(2 * rects.size());
  for (const Rect& r : rects) {
    xs.push_back(r.i0);
    xs.push_back(r.i1);
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::uint64_t empty_in = 0, area_in = 0;
  std::vector<std::pair<int, int>> ys;
  for (std::size_t a = 0; a + 1 < xs.size(); ++a) {
    const int x0 = xs[a], x1 = xs[a + 1];
    ys.clear();
    for (const Rect& r : rects)
      if (r.i0 <= x0 && r.i1 >= x1) ys.emplace_back(r.j0, r.j1);
    if (ys.empty()) continue;
    std::sort(ys.begin(), ys.end());
    int lo = ys[0].first, hi = ys[0].second;
    const auto flush = [&] {
      empty_in += f.count(x0, x1, lo, hi);
      area_in += static_cast<std::uint64_t>(x1 - x0) * static_cast<std::uint64_t>(hi - lo);
    };
    for (std::size_t k = 1; k < ys.size(); ++k) {
      if (ys[k].first <= hi) {
        hi = std::max(hi, ys[k].second);
        continue;
      }
      flush();
      lo = ys[k].first;
      hi = ys[k].second;
    }
    flush();
  }
  const std::uint64_t n = f.pixels();
  if (area_in == 0 || area_in >= n) return std::nullopt;
  return std::make_pair(static_cast<double>(empty_in) / static_cast<double>(area_in),
                        static_cast<double>(f.total - empty_in) / static_cast<double>(n - area_in));
}

void place_null_2d(const EmptyField& f, std::span<const PixelWindow> observed, std::vector<PixelWindow>& out,
                   std::mt19937_64& rng) {
  out.assign(observed.begin(), observed.end());
  // A shifted window that would run over a layer end is left out of the
  // draw, as a real one is: the layer's ends (a full start deposit, a thin
  // end) are then as rarely inside a null window as inside a real one. A
  // shift that would leave no window is drawn again.
  int shift = 0;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    shift = static_cast<int>(index_below(rng, static_cast<std::size_t>(f.nx)));
    if (std::any_of(out.begin(), out.end(),
                    [&](const PixelWindow& w) { return (w.i0 + shift) % f.nx + std::min(w.cols, f.nx) <= f.nx; }))
      break;
  }
  for (PixelWindow& w : out) {
    w.i0 = (w.i0 + shift) % f.nx;
    if (w.i0 + std::min(w.cols, f.nx) > f.nx) w.cols = 0;
    if (w.rows >= f.ny) continue;
    const int room = f.periodic_y ? f.ny : f.ny - w.rows + 1;
    w.j0 = static_cast<int>(index_below(rng, static_cast<std::size_t>(room)));
  }
}

std::optional<CaseNull> pixel_case_null(const EmptyField& f, const std::vector<PixelWindow>& windows,
                                        std::size_t permutations, std::mt19937_64& rng, const std::string& name,
                                        const std::string& base, std::vector<std::string>& notes) {
  if (windows.empty()) return std::nullopt;
  const auto observed = inside_outside_2d(f, windows);
  if (!observed) {
    notes.push_back(name + ": the 2D jam windows cover the whole layer: left out of the correlation");
    return std::nullopt;
  }
  CaseNull out;
  CaseContrast& k = out.contrast;
  k.name = name;
  k.base = base;
  k.windows = windows.size();
  k.empty_inside = observed->first;
  k.empty_outside = observed->second;
  k.statistic = observed->first - observed->second;
  out.null.resize(permutations);
  std::vector<PixelWindow> moved;
  for (std::size_t i = 0; i < permutations; ++i) {
    place_null_2d(f, windows, moved, rng);
    const auto io = inside_outside_2d(f, moved);
    out.null[i] = io ? io->first - io->second : 0.0;
  }
  if (!finish_case_null(out, notes)) return std::nullopt;
  return out;
}

CaseWindows2D case_windows_2d(const PoolCase& c, const Windows2DParams& p) {
  CaseWindows2D out;
  const std::optional<double> d90 = c.heap_d90 ? c.heap_d90 : c.d90;
  out.half_width = p.half_width ? *p.half_width : (d90 ? *d90 : 0.0);
  if (c.mask_nx < 1 || c.mask_ny < 1) return out;
  const double dx = c.mask_dx, dy = c.mask_dy;
  const int half_rows = static_cast<int>(std::lround(out.half_width / dy));
  const int rows = 2 * half_rows + 1;
  for (const PlacedEvent& e : case_placed_events(c, p.mode, p.after_peak_window)) {
    PixelWindow w;
    w.i0 = static_cast<int>(std::floor((e.window.x_start - c.x_min) / dx + 1e-9));
    if (w.i0 < 0 || w.i0 >= c.mask_nx) continue;
    w.cols = std::clamp(static_cast<int>(std::lround(e.window.width / dx)), 1, c.mask_nx - w.i0);
    const PoolEvent& ev = c.events[e.event];
    const bool has_y = ev.primary && ev.primary->base_y && out.half_width > 0.0;
    if (!has_y || rows >= c.mask_ny) {
      w.j0 = 0;
      w.rows = c.mask_ny;
      if (!has_y) ++out.whole_width;
    } else {
      double y = *ev.primary->base_y - c.y_min;
      if (c.periodic_y) y -= c.width * std::floor(y / c.width);
      const int jc = std::clamp(static_cast<int>(std::floor(y / dy)), 0, c.mask_ny - 1);
      w.j0 = jc - half_rows;
      w.rows = rows;
      if (!c.periodic_y) {
        // A strip cut by the side wall keeps its rows inside the image.
        w.j0 = std::clamp(w.j0, 0, c.mask_ny - rows);
      }
    }
    out.windows.push_back(w);
    out.events.push_back(e.event);
  }
  return out;
}

std::vector<std::uint8_t> case_empty_mask(const PoolCase& c) {
  std::vector<std::uint8_t> empty = layer::read_coverage_png(c.mask_file, c.mask_nx, c.mask_ny).covered;
  for (std::uint8_t& v : empty) v = v ? 0 : 1;
  return empty;
}

EmptyField case_empty_field(const PoolCase& c) {
  return EmptyField::from_empty(c.mask_nx, c.mask_ny, c.periodic_y, case_empty_mask(c));
}

JamLayerPool2D pool_jam_layer_2d(const std::vector<const PoolCase*>& cases, const Windows2DParams& p,
                                 std::vector<std::string>& notes) {
  JamLayerPool2D out;
  out.pool.mode = p.mode;
  out.half_width = p.half_width;
  std::vector<CaseNull> nulls;
  for (const PoolCase* c : cases) {
    if (c->events.empty()) continue;
    if (c->mask_file.empty()) {
      notes.push_back(c->name + ": no layer_mask.png (analysed by an older jamscope; jamscope study --reanalyse): "
                                "left out of the 2D correlation");
      continue;
    }
    const CaseWindows2D w = case_windows_2d(*c, p);
    if (w.windows.empty()) {
      notes.push_back(c->name + ": no jam window lies whole on the layer at constant speed: left out of the "
                                "correlation");
      continue;
    }
    EmptyField field;
    try {
      field = case_empty_field(*c);
    } catch (const std::exception& e) {
      notes.push_back(c->name + ": " + e.what() + ": left out of the 2D correlation");
      continue;
    }
    std::mt19937_64 rng = case_stream(p.seed, c->name + "|" + c->dir.string() + "|2d");
    if (auto n = pixel_case_null(field, w.windows, p.permutations, rng, c->name, c->base, notes)) {
      out.whole_width_windows += w.whole_width;
      out.windows += w.windows.size();
      nulls.push_back(std::move(*n));
    }
  }
  std::vector<const CaseNull*> all;
  std::map<std::string, std::vector<const CaseNull*>> by_base;
  for (const CaseNull& n : nulls) {
    all.push_back(&n);
    by_base[n.contrast.base].push_back(&n);
  }
  const std::string method =
      "stratified permutation test on the coverage mask: per case the mean emptiness of the pixels inside the jam "
      "windows (" +
      std::string(jam_layer::to_string(p.mode)) +
      " along x; the primary chain's base point -+ " +
      (p.half_width ? std::to_string(*p.half_width) + " m" : std::string("1 D90")) +
      " along y, the whole width without a chain) minus outside, standardised by its own null (the window set "
      "shifted circularly along x as a whole, each window's y uniform; " +
      std::to_string(p.permutations) + " placements), summed over the cases; one-sided p";
  out.pool.overall = combine_case_nulls(all, p.seed, method);
  for (const auto& [base, list] : by_base)
    if (auto c = combine_case_nulls(list, p.seed, method)) out.pool.by_base.emplace(base, std::move(*c));
  return out;
}

}  // namespace jam::pool
