// Rendering of plot::Figure with OpenCV's drawing primitives (lines, polygons,
// rectangles, text, weighted blending for transparency). Everything that
// touches pixels goes through OpenCV; this file only does the geometry: data
// -> pixel mapping, clipping, dashes, layout.
#include "analysis/plot/figure.hpp"


#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

#include "analysis/plot/ticks.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::plot {

// ------------------------------------------------------------------ Axes (data only)

Axes& Axes::plot(std::span<const double> x, std::span<const double> y, const LineStyle& style,
                 std::string label) {
  if (x.size() != y.size()) throw std::invalid_argument("plot: x and y sizes differ");
  if (!label.empty()) legend_order_.emplace_back(Kind::line, lines_.size());
  lines_.push_back({{x.begin(), x.end()}, {y.begin(), y.end()}, style, std::move(label)});
  return *this;
}

Axes& Axes::hline(double y, const LineStyle& style, std::string label) {
  if (!label.empty()) legend_order_.emplace_back(Kind::hline, hlines_.size());
  hlines_.push_back({y, style, std::move(label)});
  return *this;
}

Axes& Axes::scatter(std::span<const double> x, std::span<const double> y,
                    const MarkerStyle& style, std::string label) {
  if (x.size() != y.size()) throw std::invalid_argument("scatter: x and y sizes differ");
  if (!label.empty()) legend_order_.emplace_back(Kind::markers, markers_.size());
  markers_.push_back({{x.begin(), x.end()}, {y.begin(), y.end()}, style, std::move(label)});
  return *this;
}

Axes& Axes::xspan(double x0, double x1, const FillStyle& style, std::string label) {
  if (!label.empty()) legend_order_.emplace_back(Kind::fill, fills_.size());
  fills_.push_back({std::min(x0, x1), 0.0, std::max(x0, x1), 0.0, true, style, std::move(label)});
  return *this;
}

Axes& Axes::box(double x0, double y0, double x1, double y1, const FillStyle& style,
                std::string label) {
  if (!label.empty()) legend_order_.emplace_back(Kind::fill, fills_.size());
  fills_.push_back({std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1), false,
                    style, std::move(label)});
  return *this;
}

Axes& Axes::text(double x, double y, std::string t, Color color) {
  texts_.push_back({x, y, std::move(t), color});
  return *this;
}

Axes& Axes::image(double x0, double y0, double x1, double y1, int width, int height,
                  std::vector<std::uint8_t> rgb) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3u)
    throw std::invalid_argument("Axes::image: expected width x height x 3 bytes");
  images_.push_back({x0, y0, x1, y1, width, height, std::move(rgb)});
  return *this;
}

Axes& Axes::circles(std::span<const double> x, std::span<const double> y, std::span<const double> r,
                    const FillStyle& style) {
  if (x.size() != y.size() || x.size() != r.size())
    throw std::invalid_argument("Axes::circles: x, y and r must have the same size");
  circles_.push_back({{x.begin(), x.end()}, {y.begin(), y.end()}, {r.begin(), r.end()}, style});
  return *this;
}

Axes& Axes::title(std::string t) {
  title_ = std::move(t);
  return *this;
}
Axes& Axes::xlabel(std::string t) {
  xlabel_ = std::move(t);
  return *this;
}
Axes& Axes::ylabel(std::string t) {
  ylabel_ = std::move(t);
  return *this;
}
Axes& Axes::xlim(double lo, double hi) {
  xlim_ = {std::min(lo, hi), std::max(lo, hi)};
  return *this;
}
Axes& Axes::ylim(double lo, double hi) {
  ylim_ = {std::min(lo, hi), std::max(lo, hi)};
  return *this;
}
Axes& Axes::legend(Corner where, int columns) {
  legend_ = where;
  legend_columns_ = static_cast<std::size_t>(std::max(1, columns));
  return *this;
}
Axes& Axes::yticks(bool on) {
  yticks_ = on;
  return *this;
}

Axes& Axes::grid(bool on) {
  grid_ = on;
  return *this;
}

namespace {

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(hi >= lo); }
};

// A range that can be drawn: finite and not degenerate.
std::pair<double, double> usable(Extent e, double pad_fraction) {
  if (e.empty()) return {0.0, 1.0};
  if (!(e.hi > e.lo)) {
    const double pad = e.lo != 0.0 ? 0.05 * std::abs(e.lo) : 0.5;
    return {e.lo - pad, e.hi + pad};
  }
  const double pad = pad_fraction * (e.hi - e.lo);
  return {e.lo - pad, e.hi + pad};
}

}  // namespace

std::pair<double, double> Axes::x_range() const {
  if (xlim_) {
    Extent e;
    e.add(xlim_->first);
    e.add(xlim_->second);
    return usable(e, 0.0);
  }
  Extent e;
  for (const auto& l : lines_)
    for (double v : l.x) e.add(v);
  for (const auto& m : markers_)
    for (double v : m.x) e.add(v);
  for (const auto& f : fills_) {
    e.add(f.x0);
    e.add(f.x1);
  }
  for (const auto& im : images_) {
    e.add(im.x0);
    e.add(im.x1);
  }
  for (const auto& c : circles_)
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      e.add(c.x[i] - c.r[i]);
      e.add(c.x[i] + c.r[i]);
    }
  // Time axes read best tight: the signal starts and ends at the frame.
  return usable(e, 0.0);
}

std::pair<double, double> Axes::y_range() const {
  if (ylim_) {
    Extent e;
    e.add(ylim_->first);
    e.add(ylim_->second);
    return usable(e, 0.0);
  }
  Extent e;
  for (const auto& l : lines_)
    for (double v : l.y) e.add(v);
  for (const auto& m : markers_)
    for (double v : m.y) e.add(v);
  for (const auto& h : hlines_) e.add(h.y);
  for (const auto& f : fills_) {
    if (f.full_height) continue;
    e.add(f.y0);
    e.add(f.y1);
  }
  for (const auto& im : images_) {
    e.add(im.y0);
    e.add(im.y1);
  }
  for (const auto& c : circles_)
    for (std::size_t i = 0; i < c.y.size(); ++i) {
      e.add(c.y[i] - c.r[i]);
      e.add(c.y[i] + c.r[i]);
    }
  // An image alone fills its rectangle exactly: no room above or below it.
  const bool only_images = !images_.empty() && lines_.empty() && markers_.empty() && hlines_.empty();
  return usable(e, only_images ? 0.0 : 0.05);
}

// ------------------------------------------------------------------ Figure

Figure::Figure(int width, int height) : width_(width), height_(height) {
  if (width < 200 || height < 150) throw std::invalid_argument("figure: at least 200 x 150 px");
}

Axes& Figure::add_axes(double relative_height) {
  if (!(relative_height > 0.0)) throw std::invalid_argument("figure: relative_height must be > 0");
  return axes_.emplace_back(relative_height);
}

Figure& Figure::title(std::string t) {
  title_ = std::move(t);
  return *this;
}

namespace {

constexpr int font = cv::FONT_HERSHEY_SIMPLEX;
constexpr double tick_scale = 0.42;
constexpr double label_scale = 0.48;
constexpr double title_scale = 0.52;
constexpr double figure_title_scale = 0.62;
constexpr int shift = 3;  // fixed-point bits of sub-pixel coordinates
constexpr double sub = 1 << shift;

cv::Scalar bgr(Color c) { return {double(c.b), double(c.g), double(c.r)}; }

cv::Size text_size(const std::string& s, double scale, int* baseline = nullptr) {
  int b = 0;
  const cv::Size sz = cv::getTextSize(s, font, scale, 1, &b);
  if (baseline) *baseline = b;
  return sz;
}

void put_text(cv::Mat& img, const std::string& s, cv::Point at, double scale, Color c) {
  cv::putText(img, s, at, font, scale, bgr(c), 1, cv::LINE_AA);
}

// Text and scale that fit max_width: down to 3/4 of the scale, then cut.
std::pair<std::string, double> fit_text(std::string s, double scale, int max_width) {
  const double smallest = 0.75 * scale;
  while (scale > smallest && text_size(s, scale).width > max_width) scale -= 0.02;
  if (text_size(s, scale).width <= max_width) return {s, scale};
  while (s.size() > 4 && text_size(s + "...", scale).width > max_width) s.pop_back();
  return {s + "...", scale};
}

// Text turned 90 degrees counter-clockwise, centred on (cx, cy): the y label.
void put_vertical_text(cv::Mat& img, const std::string& s, int cx, int cy, double scale) {
  int base = 0;
  const cv::Size sz = text_size(s, scale, &base);
  cv::Mat strip(sz.height + base + 4, sz.width + 4, img.type(), cv::Scalar(255, 255, 255));
  put_text(strip, s, {2, sz.height + 2}, scale, palette::black);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(cx - turned.cols / 2, cy - turned.rows / 2, turned.cols, turned.rows);
  dst &= cv::Rect(0, 0, img.cols, img.rows);
  if (dst.area() <= 0) return;
  const cv::Rect src(dst.x - (cx - turned.cols / 2), dst.y - (cy - turned.rows / 2), dst.width,
                     dst.height);
  turned(src).copyTo(img(dst));
}

// Data -> pixel coordinates of one panel's plot area (pixels relative to the area).
struct Mapping {
  double x0, x1, y0, y1;
  int w, h;
  double px(double x) const { return (x - x0) / (x1 - x0) * w; }
  double py(double y) const { return h - (y - y0) / (y1 - y0) * h; }
};

struct P {
  double x, y;
};

// Liang-Barsky clipping of segment a-b to [lo, hi]^2 boxes; false when it misses.
bool clip(P& a, P& b, double xlo, double ylo, double xhi, double yhi) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - xlo, xhi - a.x, a.y - ylo, yhi - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const P a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

cv::Point fixed(P p) {
  return {static_cast<int>(std::lround(p.x * sub)), static_cast<int>(std::lround(p.y * sub))};
}

// Pixel polylines of a data series: split at non-finite values, reduced to a
// min/max envelope per pixel column when there are far more points than
// columns (the drawn line looks the same, at a fraction of the cost), and
// clipped to the area with a small margin.
std::vector<std::vector<P>> pixel_runs(const std::vector<double>& x, const std::vector<double>& y,
                                       const Mapping& m) {
  std::vector<std::vector<P>> raw(1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      if (!raw.back().empty()) raw.emplace_back();
      continue;
    }
    raw.back().push_back({m.px(x[i]), m.py(y[i])});
  }
  std::vector<std::vector<P>> reduced;
  for (auto& run : raw) {
    if (run.size() <= 4 * static_cast<std::size_t>(m.w)) {
      reduced.push_back(std::move(run));
      continue;
    }
    std::vector<P> out;
    std::size_t i = 0;
    while (i < run.size()) {
      const double col = std::floor(run[i].x);
      std::size_t j = i, lo = i, hi = i;
      while (j < run.size() && std::floor(run[j].x) == col) {
        if (run[j].y < run[lo].y) lo = j;
        if (run[j].y > run[hi].y) hi = j;
        ++j;
      }
      out.push_back(run[i]);
      const std::size_t a = std::min(lo, hi), b = std::max(lo, hi);
      if (a != i) out.push_back(run[a]);
      if (b != a && b != i) out.push_back(run[b]);
      if (j - 1 != b && j - 1 != i) out.push_back(run[j - 1]);
      i = j;
    }
    reduced.push_back(std::move(out));
  }
  std::vector<std::vector<P>> clipped;
  const double margin = 4.0;
  for (const auto& run : reduced) {
    if (run.size() == 1) {
      clipped.push_back(run);
      continue;
    }
    std::vector<P> cur;
    for (std::size_t i = 0; i + 1 < run.size(); ++i) {
      P a = run[i], b = run[i + 1];
      const P a_in = a;
      if (!clip(a, b, -margin, -margin, m.w + margin, m.h + margin)) {
        if (cur.size() > 1) clipped.push_back(std::move(cur));
        cur.clear();
        continue;
      }
      const bool continues = !cur.empty() && a.x == a_in.x && a.y == a_in.y;
      if (!continues) {
        if (cur.size() > 1) clipped.push_back(std::move(cur));
        cur = {a};
      }
      cur.push_back(b);
    }
    if (cur.size() > 1) clipped.push_back(std::move(cur));
  }
  return clipped;
}

void draw_run(cv::Mat& img, const std::vector<P>& run, const LineStyle& s) {
  if (run.size() < 2) return;
  const int width = std::max(1, s.width);
  if (s.dash == Dash::solid) {
    std::vector<cv::Point> pts;
    pts.reserve(run.size());
    for (const P& p : run) pts.push_back(fixed(p));
    cv::polylines(img, pts, false, bgr(s.color), width, cv::LINE_AA, shift);
    return;
  }
  // Dashes follow the path length, so the pattern runs on across vertices.
  const double on = (s.dash == Dash::dashed ? 7.0 : 1.5) * width;
  const double off = (s.dash == Dash::dashed ? 5.0 : 3.5) * width;
  double phase = 0.0;  // position within the on+off period
  for (std::size_t i = 0; i + 1 < run.size(); ++i) {
    const P a = run[i], b = run[i + 1];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double t = 0.0;
    while (t < len) {
      const bool drawing = phase < on;
      const double left = drawing ? on - phase : on + off - phase;
      const double step = std::min(left, len - t);
      if (drawing) {
        const P p0{a.x + (b.x - a.x) * t / len, a.y + (b.y - a.y) * t / len};
        const P p1{a.x + (b.x - a.x) * (t + step) / len, a.y + (b.y - a.y) * (t + step) / len};
        cv::line(img, fixed(p0), fixed(p1), bgr(s.color), width, cv::LINE_AA, shift);
      }
      t += step;
      phase += step;
      if (phase >= on + off) phase -= on + off;
    }
  }
}

void draw_marker(cv::Mat& img, P c, const MarkerStyle& s) {
  const double r = std::max(1.0, 0.5 * s.size);
  const cv::Scalar col = bgr(s.color);
  const int thick = s.filled ? cv::FILLED : 1;
  switch (s.shape) {
    case MarkerShape::circle:
      cv::circle(img, fixed(c), static_cast<int>(std::lround(r * sub)), col, thick, cv::LINE_AA,
                 shift);
      break;
    case MarkerShape::square:
      cv::rectangle(img, fixed({c.x - r, c.y - r}), fixed({c.x + r, c.y + r}), col, thick,
                    cv::LINE_AA, shift);
      break;
    case MarkerShape::triangle_up:
    case MarkerShape::triangle_down: {
      const double d = s.shape == MarkerShape::triangle_up ? -1.0 : 1.0;  // pixel y grows down
      const std::vector<cv::Point> tri{fixed({c.x, c.y + d * r}),
                                       fixed({c.x - r, c.y - d * r * 0.8}),
                                       fixed({c.x + r, c.y - d * r * 0.8})};
      if (s.filled) {
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{tri}, col, cv::LINE_AA, shift);
      } else {
        cv::polylines(img, tri, true, col, 1, cv::LINE_AA, shift);
      }
      break;
    }
    case MarkerShape::cross:
      cv::line(img, fixed({c.x - r, c.y - r}), fixed({c.x + r, c.y + r}), col, 1, cv::LINE_AA,
               shift);
      cv::line(img, fixed({c.x - r, c.y + r}), fixed({c.x + r, c.y - r}), col, 1, cv::LINE_AA,
               shift);
      break;
    case MarkerShape::plus:
      cv::line(img, fixed({c.x - r, c.y}), fixed({c.x + r, c.y}), col, 1, cv::LINE_AA, shift);
      cv::line(img, fixed({c.x, c.y - r}), fixed({c.x, c.y + r}), col, 1, cv::LINE_AA, shift);
      break;
  }
}

// A translucent rectangle: the colour blended over what is there.
void fill_rect(cv::Mat& img, cv::Rect r, const FillStyle& s) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  if (r.area() <= 0) return;
  cv::Mat region = img(r);
  const double a = std::clamp(s.alpha, 0.0, 1.0);
  const cv::Mat layer(region.size(), region.type(), bgr(s.color));
  cv::addWeighted(layer, a, region, 1.0 - a, 0.0, region);
  if (s.edge) cv::rectangle(img, r, bgr(*s.edge), 1, cv::LINE_8);
}

// Pixel rectangle of a fill; at least 2 px wide so a 1 ms jam on a 0.5 s axis
// still shows.
cv::Rect fill_pixels(const Axes::Fill& f, const Mapping& m) {
  const double lim = 1e6;  // keeps far-off fills within int range before clipping
  double x0 = std::clamp(m.px(f.x0), -lim, lim), x1 = std::clamp(m.px(f.x1), -lim, lim);
  double y0 = f.full_height ? 0.0 : std::clamp(m.py(f.y1), -lim, lim);
  double y1 = f.full_height ? m.h : std::clamp(m.py(f.y0), -lim, lim);
  if (x1 - x0 < 2.0) {
    const double c = 0.5 * (x0 + x1);
    x0 = c - 1.0;
    x1 = c + 1.0;
  }
  const int ix0 = static_cast<int>(std::floor(x0)), ix1 = static_cast<int>(std::ceil(x1));
  const int iy0 = static_cast<int>(std::floor(y0)), iy1 = static_cast<int>(std::ceil(y1));
  return {ix0, iy0, std::max(1, ix1 - ix0), std::max(1, iy1 - iy0)};
}

// Data points of the panel (lines and markers) that fall inside r, in pixels.
std::size_t points_inside(const Axes& ax, const Mapping& m, const cv::Rect& r) {
  std::size_t n = 0;
  auto count = [&](const std::vector<double>& x, const std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double px = m.px(x[i]), py = m.py(y[i]);
      if (px >= r.x && px <= r.x + r.width && py >= r.y && py <= r.y + r.height) ++n;
    }
  };
  for (const auto& l : ax.lines()) count(l.x, l.y);
  for (const auto& mk : ax.markers()) count(mk.x, mk.y);
  return n;
}

const std::string& label_of(const Axes& ax, const std::pair<Axes::Kind, std::size_t>& e) {
  switch (e.first) {
    case Axes::Kind::line: return ax.lines()[e.second].label;
    case Axes::Kind::hline: return ax.hlines()[e.second].label;
    case Axes::Kind::markers: return ax.markers()[e.second].label;
    case Axes::Kind::fill: break;
  }
  return ax.fills()[e.second].label;
}

// Size and columns of a panel's legend; entries fill the columns top to bottom.
struct LegendLayout {
  int w = 0, h = 0;
  std::size_t rows = 0;
  std::vector<int> column_x;  // relative to the box
};
constexpr int legend_row = 18, legend_swatch = 28, legend_pad = 7, legend_gap = 6;

LegendLayout legend_layout(const Axes& ax) {
  LegendLayout l;
  const auto& order = ax.legend_order();
  if (order.empty()) return l;
  const std::size_t columns = std::clamp<std::size_t>(ax.legend_columns(), 1, order.size());
  l.rows = (order.size() + columns - 1) / columns;
  std::vector<int> column_w(columns, 0);
  for (std::size_t i = 0; i < order.size(); ++i) {
    int& cw = column_w[i / l.rows];
    cw = std::max(cw, legend_swatch + legend_gap + text_size(label_of(ax, order[i]), tick_scale).width);
  }
  l.column_x.assign(columns, legend_pad);
  for (std::size_t c = 1; c < columns; ++c) l.column_x[c] = l.column_x[c - 1] + column_w[c - 1] + 14;
  l.w = l.column_x.back() + column_w.back() + legend_pad;
  l.h = legend_pad + legend_row * static_cast<int>(l.rows) + legend_pad / 2;
  return l;
}

void draw_legend(cv::Mat& img, const Axes& ax, const LegendLayout& l, const cv::Rect& box) {
  const auto& order = ax.legend_order();
  fill_rect(img, box, {{255, 255, 255}, 0.85, palette::grey});
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int cy = box.y + legend_pad + legend_row * static_cast<int>(i % l.rows) + legend_row / 2;
    const double sx0 = box.x + l.column_x[i / l.rows], sx1 = sx0 + legend_swatch;
    const auto& e = order[i];
    switch (e.first) {
      case Axes::Kind::line:
        draw_run(img, {{sx0, double(cy)}, {sx1, double(cy)}}, ax.lines()[e.second].style);
        break;
      case Axes::Kind::hline:
        draw_run(img, {{sx0, double(cy)}, {sx1, double(cy)}}, ax.hlines()[e.second].style);
        break;
      case Axes::Kind::markers:
        draw_marker(img, {0.5 * (sx0 + sx1), double(cy)}, ax.markers()[e.second].style);
        break;
      case Axes::Kind::fill: {
        const FillStyle& st = ax.fills()[e.second].style;
        fill_rect(img, cv::Rect(static_cast<int>(sx0), cy - 6, legend_swatch, 12),
                  {st.color, std::max(st.alpha, 0.35), st.edge});
        break;
      }
    }
    put_text(img, label_of(ax, e), {static_cast<int>(sx1) + legend_gap, cy + 5}, tick_scale,
             palette::black);
  }
}

// The legend box inside the plot area at a corner (best: the one that hides least).
cv::Rect legend_box_inside(const Axes& ax, const LegendLayout& l, Corner corner, const Mapping& m) {
  const int margin = 8;
  auto box_at = [&](Corner c) {
    const bool right = c == Corner::upper_right || c == Corner::lower_right;
    const bool top = c == Corner::upper_right || c == Corner::upper_left;
    return cv::Rect(right ? m.w - l.w - margin : margin, top ? margin : m.h - l.h - margin, l.w, l.h);
  };
  if (corner != Corner::best) return box_at(corner);
  // A shaded span under the box hides what it marks: it weighs like many points.
  auto cost = [&](const cv::Rect& r) {
    std::size_t n = points_inside(ax, m, r);
    for (const auto& f : ax.fills())
      if ((fill_pixels(f, m) & r).area() > 0) n += 50;
    return n;
  };
  Corner chosen = Corner::upper_right;
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const Corner c : {Corner::upper_right, Corner::upper_left, Corner::lower_right, Corner::lower_left}) {
    const std::size_t n = cost(box_at(c));
    if (n < fewest) {
      fewest = n;
      chosen = c;
    }
  }
  return box_at(chosen);
}

// Room a panel needs above its plot area: title and a legend placed above.
int legend_above_height(const Axes& ax) {
  if (ax.legend_corner() != Corner::above || ax.legend_order().empty()) return 0;
  return legend_layout(ax).h + 6;
}

// The raster resampled onto its data rectangle (area averaging when it
// shrinks, nearest pixel when it grows, so particle edges stay sharp) and
// clipped to the panel.
void draw_image(cv::Mat& plot, const Axes::Image& im, const Mapping& m) {
  const double px0 = m.px(std::min(im.x0, im.x1)), px1 = m.px(std::max(im.x0, im.x1));
  const double py0 = m.py(std::max(im.y0, im.y1)), py1 = m.py(std::min(im.y0, im.y1));
  const int w = static_cast<int>(std::lround(px1 - px0)), h = static_cast<int>(std::lround(py1 - py0));
  if (w <= 0 || h <= 0 || w > 20000 || h > 20000) return;
  cv::Mat src(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
  cv::Mat bgr_src;
  cv::cvtColor(src, bgr_src, cv::COLOR_RGB2BGR);
  cv::Mat scaled;
  const bool shrink = w < im.width || h < im.height;
  cv::resize(bgr_src, scaled, cv::Size(w, h), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_NEAREST);
  const cv::Rect dst(static_cast<int>(std::lround(px0)), static_cast<int>(std::lround(py0)), w, h);
  const cv::Rect visible = dst & cv::Rect(0, 0, plot.cols, plot.rows);
  if (visible.empty()) return;
  scaled(cv::Rect(visible.x - dst.x, visible.y - dst.y, visible.width, visible.height)).copyTo(plot(visible));
}

// Filled ellipses blended at the style's alpha, outlines on top; sub-pixel
// centres (OpenCV's shift) so small particles keep their size.
void draw_circles(cv::Mat& plot, const Axes::Circles& c, const Mapping& m) {
  const double scale = sub;
  const double sx = m.w / (m.x1 - m.x0), sy = m.h / (m.y1 - m.y0);
  auto draw = [&](cv::Mat& img, Color colour, int thickness) {
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      const cv::Point centre(static_cast<int>(std::lround(m.px(c.x[i]) * scale)),
                             static_cast<int>(std::lround(m.py(c.y[i]) * scale)));
      const cv::Size axes(std::max(1, static_cast<int>(std::lround(c.r[i] * sx * scale))),
                          std::max(1, static_cast<int>(std::lround(c.r[i] * sy * scale))));
      cv::ellipse(img, centre, axes, 0.0, 0.0, 360.0, bgr(colour), thickness, cv::LINE_AA, shift);
    }
  };
  cv::Mat fill = plot.clone();
  draw(fill, c.style.color, cv::FILLED);
  const double a = std::clamp(c.style.alpha, 0.0, 1.0);
  cv::addWeighted(fill, a, plot, 1.0 - a, 0.0, plot);
  if (c.style.edge) draw(plot, *c.style.edge, 1);
}

void draw_panel(cv::Mat& canvas, const Axes& ax, const cv::Rect& area) {
  const auto [x0, x1] = ax.x_range();
  const auto [y0, y1] = ax.y_range();
  const Mapping m{x0, x1, y0, y1, area.width, area.height};
  const std::vector<double> xt = nice_ticks(x0, x1, std::max(3, area.width / 110));
  const std::vector<double> yt =
      ax.yticks_on() ? nice_ticks(y0, y1, std::max(3, area.height / 45)) : std::vector<double>{};
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : nice_step(x1 - x0);
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : nice_step(y1 - y0);

  cv::Mat plot = canvas(area);
  if (ax.grid_on()) {
    for (double v : xt) {
      const int px = static_cast<int>(std::lround(m.px(v)));
      cv::line(plot, {px, 0}, {px, area.height - 1}, bgr(palette::light_grey), 1, cv::LINE_8);
    }
    for (double v : yt) {
      const int py = static_cast<int>(std::lround(m.py(v)));
      cv::line(plot, {0, py}, {area.width - 1, py}, bgr(palette::light_grey), 1, cv::LINE_8);
    }
  }
  for (const auto& im : ax.images()) draw_image(plot, im, m);
  for (const auto& f : ax.fills()) fill_rect(plot, fill_pixels(f, m), f.style);
  for (const auto& h : ax.hlines()) {
    const double py = m.py(h.y);
    if (py >= -1.0 && py <= area.height + 1.0) draw_run(plot, {{0.0, py}, {double(area.width), py}}, h.style);
  }
  for (const auto& c : ax.circle_sets()) draw_circles(plot, c, m);
  for (const auto& l : ax.lines()) {
    for (const auto& run : pixel_runs(l.x, l.y, m)) draw_run(plot, run, l.style);
  }
  for (const auto& mk : ax.markers()) {
    for (std::size_t i = 0; i < mk.x.size(); ++i) {
      if (!std::isfinite(mk.x[i]) || !std::isfinite(mk.y[i])) continue;
      const P c{m.px(mk.x[i]), m.py(mk.y[i])};
      if (c.x < -20 || c.y < -20 || c.x > area.width + 20 || c.y > area.height + 20) continue;
      draw_marker(plot, c, mk.style);
    }
  }
  for (const auto& t : ax.texts()) {
    const P c{m.px(t.x), m.py(t.y)};
    if (c.x < -1e4 || c.y < -1e4 || c.x > 1e4 || c.y > 1e4) continue;
    put_text(plot, t.text, {static_cast<int>(c.x), static_cast<int>(c.y)}, tick_scale, t.color);
  }
  const int above = legend_above_height(ax);
  if (ax.legend_corner() && !ax.legend_order().empty()) {
    const LegendLayout l = legend_layout(ax);
    if (*ax.legend_corner() == Corner::above) {
      draw_legend(canvas, ax, l, cv::Rect(area.x + (area.width - l.w) / 2, area.y - l.h - 4, l.w, l.h));
    } else {
      draw_legend(plot, ax, l, legend_box_inside(ax, l, *ax.legend_corner(), m));
    }
  }

  // Frame, ticks and labels outside the area.
  cv::rectangle(canvas, area, bgr(palette::black), 1, cv::LINE_8);
  for (double v : xt) {
    const int px = area.x + static_cast<int>(std::lround(m.px(v)));
    const int yb = area.y + area.height;
    cv::line(canvas, {px, yb}, {px, yb + 4}, bgr(palette::black), 1, cv::LINE_8);
    const std::string s = format_tick(v, xstep);
    const cv::Size sz = text_size(s, tick_scale);
    put_text(canvas, s, {px - sz.width / 2, yb + 8 + sz.height}, tick_scale, palette::black);
  }
  for (double v : yt) {
    const int py = area.y + static_cast<int>(std::lround(m.py(v)));
    cv::line(canvas, {area.x - 4, py}, {area.x, py}, bgr(palette::black), 1, cv::LINE_8);
    const std::string s = format_tick(v, ystep);
    const cv::Size sz = text_size(s, tick_scale);
    put_text(canvas, s, {area.x - 8 - sz.width, py + sz.height / 2}, tick_scale, palette::black);
  }
  if (!ax.title_text().empty()) {
    const auto [text, scale] = fit_text(ax.title_text(), title_scale, area.width);
    const cv::Size sz = text_size(text, scale);
    put_text(canvas, text, {area.x + (area.width - sz.width) / 2, area.y - 8 - above}, scale,
             palette::black);
  }
  if (!ax.xlabel_text().empty()) {
    const cv::Size sz = text_size(ax.xlabel_text(), label_scale);
    put_text(canvas, ax.xlabel_text(),
             {area.x + (area.width - sz.width) / 2, area.y + area.height + 24 + sz.height},
             label_scale, palette::black);
  }
  if (!ax.ylabel_text().empty()) {
    put_vertical_text(canvas, ax.ylabel_text(), 14, area.y + area.height / 2, label_scale);
  }
}

// The widest y tick label of a panel, for one shared left margin.
int y_label_width(const Axes& ax, int area_height) {
  if (!ax.yticks_on()) return 0;
  const auto [y0, y1] = ax.y_range();
  const std::vector<double> yt = nice_ticks(y0, y1, std::max(3, area_height / 45));
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : nice_step(y1 - y0);
  int w = 0;
  for (double v : yt) w = std::max(w, text_size(format_tick(v, ystep), tick_scale).width);
  return w;
}

cv::Mat render(int width, int height, const std::string& title, const std::deque<Axes>& axes) {
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int title_h = title.empty() ? 6 : 34;
  if (!title.empty()) {
    const auto [text, scale] = fit_text(title, figure_title_scale, width - 20);
    const cv::Size sz = text_size(text, scale);
    put_text(canvas, text, {(width - sz.width) / 2, 10 + sz.height}, scale, palette::black);
  }
  if (axes.empty()) return canvas;

  std::vector<int> top(axes.size()), bottom(axes.size());
  int fixed_h = title_h;
  double weight = 0.0;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    top[i] = (axes[i].title_text().empty() ? 12 : 28) + legend_above_height(axes[i]);
    bottom[i] = 28 + (axes[i].xlabel_text().empty() ? 0 : 24);
    fixed_h += top[i] + bottom[i];
    weight += axes[i].relative_height();
  }
  const int free_h = std::max(40 * static_cast<int>(axes.size()), height - fixed_h - 4);
  std::vector<int> heights(axes.size());
  for (std::size_t i = 0; i < axes.size(); ++i) {
    heights[i] = static_cast<int>(free_h * axes[i].relative_height() / weight);
  }
  int left = 0;
  for (std::size_t i = 0; i < axes.size(); ++i)
    left = std::max(left, y_label_width(axes[i], heights[i]));
  left += 14 + 30;  // tick marks and gap, the rotated y label
  const int right = 24;

  int y = title_h;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    y += top[i];
    const cv::Rect area(left, y, std::max(20, width - left - right), std::max(20, heights[i]));
    draw_panel(canvas, axes[i], area);
    y += heights[i] + bottom[i];
  }
  return canvas;
}

// zlib's default level: about half the size of OpenCV's fastest default, for
// a few milliseconds more on a figure.
std::vector<int> png_params() { return {cv::IMWRITE_PNG_COMPRESSION, 6}; }

}  // namespace

std::vector<std::uint8_t> Figure::encode_png() const {
  const cv::Mat img = render(width_, height_, title_, axes_);
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", img, buf, png_params())) throw IoError("figure: PNG encoding failed");
  return buf;
}

void Figure::save_png(const std::string& path) const {
  namespace fs = std::filesystem;
  const cv::Mat img = render(width_, height_, title_, axes_);
  // The temporary keeps the .png ending: imwrite picks the codec by it.
  schema::write_through_temporary(
      path, "PNG",
      [&](const fs::path& tmp) {
        if (!cv::imwrite(tmp.string(), img, png_params())) throw IoError("imwrite failed");
      },
      true);
}

}  // namespace jam::plot
