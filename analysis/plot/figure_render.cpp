// plot::Figure drawn by PLplot (Debian's libplplot, the memcairo device of its cairo
// driver): the frame, ticks and tick labels, grid, lines, markers, fills, ellipses, text and
// legends are PLplot's, anti-aliased by cairo and with its fonts (so labels may hold µm, σ).
// This file only lays the panels out and maps the Figure's items onto PLplot calls.
//
// Rasters (Axes::image) are resampled by OpenCV straight into the page before PLplot draws:
// memcairo starts from the memory it is given and keeps it, so the raster lies under
// everything PLplot adds. OpenCV then encodes the page as PNG.
#include "analysis/plot/figure_render.hpp"

#include <plplot.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <span>
#include <tuple>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "analysis/plot/ticks.hpp"
#include "sim/schema/errors.hpp"

namespace jam::plot {

namespace {

// PLplot keeps its streams and its current stream in library globals: one figure at a time.
std::mutex& plplot_lock() {
  static std::mutex m;
  return m;
}

// memcairo works at cairo's 72 dpi: PLplot sizes (character height, tick length) are in mm.
constexpr double px_per_mm = 72.0 / 25.4;
double mm(double px) { return px / px_per_mm; }

// Text heights as PLplot is given them [px at 72 dpi]. The cairo driver turns them into
// points, and pango lays points out at 96 dpi, so the glyphs come out 4/3 as tall.
constexpr double tick_px = 11.0, label_px = 12.0, title_px = 13.0, figure_title_px = 16.0;
constexpr double pango_scale = 96.0 / 72.0;

// The advance of a glyph of DejaVu Sans (Debian's sans) in em, by class: what the layout
// needs to fit titles and margins, since PLplot measures text only while it draws.
double advance_em(unsigned char c) {
  if (c >= 0x80) return 0.62;  // a lead byte of µ, σ, ±...: about a lowercase letter
  if (c == ' ' || c == '.' || c == ',' || c == ';' || c == ':' || c == '\'' || c == '!' || c == '|') return 0.32;
  if (c == 'i' || c == 'j' || c == 'l' || c == 't' || c == 'f' || c == 'r' || c == '(' || c == ')' || c == '[' ||
      c == ']' || c == '/' || c == '-')
    return 0.38;
  if (c == 'm' || c == 'w') return 0.95;
  if (c == 'M' || c == 'W') return 0.90;
  if (c >= 'a' && c <= 'z') return 0.61;
  if (c >= '0' && c <= '9') return 0.64;
  if (c >= 'A' && c <= 'Z') return 0.70;
  return 0.84;  // = + % < > ...
}

double text_width_px(const std::string& s, double height_px) {
  double em = 0.0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) em += advance_em(c);  // UTF-8: count lead bytes only
  return em * pango_scale * height_px;
}

// A title that fits max_width: down to 3/4 of its height, then cut with an ellipsis.
std::pair<std::string, double> fit_text(std::string s, double height_px, double max_width) {
  const double smallest = 0.75 * height_px;
  while (height_px > smallest && text_width_px(s, height_px) > max_width) height_px -= 0.25;
  if (text_width_px(s, height_px) <= max_width) return {s, height_px};
  while (s.size() > 4 && text_width_px(s + "...", height_px) > max_width) {
    s.pop_back();
    while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xC0) == 0x80) s.pop_back();
  }
  return {s + "...", height_px};
}

// cmap0 entries for the figure's colours, allocated as they are first used.
class Colours {
 public:
  Colours() { plscmap0n(kSize); }
  PLINT operator()(Color c, double alpha = 1.0) {
    for (std::size_t i = 0; i < used_.size(); ++i)
      if (used_[i].first.r == c.r && used_[i].first.g == c.g && used_[i].first.b == c.b && used_[i].second == alpha)
        return static_cast<PLINT>(i + 1);
    if (used_.size() + 1 >= kSize) return 1;  // a figure of more colours than this draws the rest in the first
    used_.emplace_back(c, alpha);
    const PLINT index = static_cast<PLINT>(used_.size());
    plscol0a(index, c.r, c.g, c.b, std::clamp(alpha, 0.0, 1.0));
    return index;
  }
  void use(Color c, double alpha = 1.0) { plcol0((*this)(c, alpha)); }

 private:
  static constexpr PLINT kSize = 256;
  std::vector<std::pair<Color, double>> used_;
};

void set_text_height(double px) { plschr(mm(px), 1.0); }

PLINT line_style(Dash d) {
  switch (d) {
    case Dash::solid: return 1;
    case Dash::dashed: return 3;  // long dashes
    case Dash::dotted: return 2;  // short dashes
  }
  return 1;
}

void use_line(Colours& colours, const LineStyle& s) {
  colours.use(s.color);
  plwidth(std::max(1, s.width));
  pllsty(line_style(s.dash));
}

// Pixel rectangle of a panel's plot area (pixels from the page's top left) and its data range.
struct Panel {
  const Axes* axes = nullptr;
  double left = 0, top = 0, width = 0, height = 0;  // [px]
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  int above = 0;  // px reserved above the area for a legend placed above
  double px_x(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double px_y(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
  double data_per_px_x() const { return (x1 - x0) / width; }
  double data_per_px_y() const { return (y1 - y0) / height; }
};

// The panel's legend entries in call order.
struct LegendEntries {
  std::vector<PLINT> opt, text_colours, box_colours, box_patterns, line_colours, line_styles,
      symbol_colours, symbol_numbers;
  std::vector<PLFLT> box_scales, box_line_widths, line_widths, symbol_scales;
  std::vector<std::string> text, symbols;
  std::vector<const char*> text_ptr, symbol_ptr;
  std::size_t size() const { return opt.size(); }
};

const char* marker_glyph(const MarkerStyle& s) {
  switch (s.shape) {
    case MarkerShape::circle: return s.filled ? "●" : "○";
    case MarkerShape::square: return s.filled ? "■" : "□";
    case MarkerShape::triangle_up: return s.filled ? "▲" : "△";
    case MarkerShape::triangle_down: return s.filled ? "▼" : "▽";
    case MarkerShape::cross: return "×";
    case MarkerShape::plus: return "+";
  }
  return "●";
}

LegendEntries legend_entries(const Axes& ax, Colours& colours, bool visible) {
  LegendEntries e;
  const PLINT invisible = colours(palette::black, 0.0);
  for (const auto& [kind, index] : ax.legend_order()) {
    PLINT opt = 0, text_colour = visible ? colours(palette::black) : invisible;
    PLINT box_colour = invisible, line_colour = invisible, line_sty = 1, symbol_colour = invisible;
    PLFLT line_width = 1.0;
    std::string label, symbol = " ";
    switch (kind) {
      case Axes::Kind::line:
      case Axes::Kind::hline: {
        const LineStyle& s = kind == Axes::Kind::line ? ax.lines()[index].style : ax.hlines()[index].style;
        label = kind == Axes::Kind::line ? ax.lines()[index].label : ax.hlines()[index].label;
        opt = PL_LEGEND_LINE;
        line_colour = visible ? colours(s.color) : invisible;
        line_sty = line_style(s.dash);
        line_width = std::max(1, s.width);
        break;
      }
      case Axes::Kind::markers: {
        const MarkerStyle& s = ax.markers()[index].style;
        label = ax.markers()[index].label;
        opt = PL_LEGEND_SYMBOL;
        symbol_colour = visible ? colours(s.color) : invisible;
        symbol = marker_glyph(s);
        break;
      }
      case Axes::Kind::fill: {
        const FillStyle& s = ax.fills()[index].style;
        label = ax.fills()[index].label;
        opt = PL_LEGEND_COLOR_BOX;
        box_colour = visible ? colours(s.color, std::max(s.alpha, 0.35)) : invisible;
        break;
      }
    }
    if (!visible) opt = PL_LEGEND_NONE;
    e.opt.push_back(opt);
    e.text_colours.push_back(text_colour);
    e.box_colours.push_back(box_colour);
    e.box_patterns.push_back(0);
    e.box_scales.push_back(0.8);
    e.box_line_widths.push_back(1.0);
    e.line_colours.push_back(line_colour);
    e.line_styles.push_back(line_sty);
    e.line_widths.push_back(line_width);
    e.symbol_colours.push_back(symbol_colour);
    e.symbol_scales.push_back(1.0);
    e.symbol_numbers.push_back(1);
    e.text.push_back(label);
    e.symbols.push_back(symbol);
  }
  for (const auto& s : e.text) e.text_ptr.push_back(s.c_str());
  for (const auto& s : e.symbols) e.symbol_ptr.push_back(s.c_str());
  return e;
}

std::size_t legend_rows(const Axes& ax) {
  const std::size_t n = ax.legend_order().size();
  const std::size_t columns = std::clamp<std::size_t>(ax.legend_columns(), 1, std::max<std::size_t>(1, n));
  return (n + columns - 1) / columns;
}

// Legend rows are 1.6 text heights apart (pllegend's text_spacing below).
constexpr double legend_spacing = 1.6;
int legend_above_height(const Axes& ax) {
  if (ax.legend_corner() != Corner::above || ax.legend_order().empty()) return 0;
  return static_cast<int>(std::ceil((static_cast<double>(legend_rows(ax)) * legend_spacing + 1.0) * tick_px)) + 6;
}

// Draws the legend (or, visible = false, only measures it) at a PLplot position; returns its
// size in viewport fractions.
std::pair<double, double> legend(const Axes& ax, Colours& colours, PLINT position, double x, double y, bool visible) {
  LegendEntries e = legend_entries(ax, colours, visible);
  const std::size_t rows = legend_rows(ax);
  const std::size_t columns = (e.size() + rows - 1) / rows;
  PLFLT w = 0, h = 0;
  const PLINT opt = visible ? PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX : 0;
  set_text_height(tick_px);
  pllsty(1);
  plwidth(1);
  pllegend(&w, &h, opt, position, x, y, 0.05, colours({255, 255, 255}, 0.85), colours(palette::grey), 1,
           static_cast<PLINT>(rows), static_cast<PLINT>(columns), static_cast<PLINT>(e.size()), e.opt.data(), 1.0,
           1.0, legend_spacing, 0.0, e.text_colours.data(), e.text_ptr.data(), e.box_colours.data(),
           e.box_patterns.data(), e.box_scales.data(), e.box_line_widths.data(), e.line_colours.data(),
           e.line_styles.data(), e.line_widths.data(), e.symbol_colours.data(), e.symbol_scales.data(),
           e.symbol_numbers.data(), e.symbol_ptr.data());
  return {w, h};
}

// Data points of the panel (lines and markers) inside a box of viewport fractions.
std::size_t points_inside(const Panel& p, double fx0, double fx1, double fy0, double fy1) {
  std::size_t n = 0;
  auto count = [&](const std::vector<double>& x, const std::vector<double>& y) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double fx = (x[i] - p.x0) / (p.x1 - p.x0), fy = (y[i] - p.y0) / (p.y1 - p.y0);
      if (fx >= fx0 && fx <= fx1 && fy >= fy0 && fy <= fy1) ++n;
    }
  };
  for (const auto& l : p.axes->lines()) count(l.x, l.y);
  for (const auto& m : p.axes->markers()) count(m.x, m.y);
  return n;
}

PLINT corner_position(Corner c) {
  switch (c) {
    case Corner::upper_left: return PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT;
    case Corner::lower_right: return PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
    case Corner::lower_left: return PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_LEFT;
    case Corner::above: return PL_POSITION_OUTSIDE | PL_POSITION_TOP;
    case Corner::upper_right:
    case Corner::best: break;
  }
  return PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_RIGHT;
}

// The corner whose legend box hides the fewest data points; a shaded span under it weighs
// like 50 points, since the box would hide what the span marks.
Corner best_corner(const Panel& p, Colours& colours, double margin_x, double margin_y) {
  const auto [w, h] = legend(*p.axes, colours, corner_position(Corner::upper_right), margin_x, margin_y, false);
  Corner chosen = Corner::upper_right;
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const Corner c : {Corner::upper_right, Corner::upper_left, Corner::lower_right, Corner::lower_left}) {
    const bool right = c == Corner::upper_right || c == Corner::lower_right;
    const bool top = c == Corner::upper_right || c == Corner::upper_left;
    const double fx0 = right ? 1.0 - margin_x - w : margin_x, fy0 = top ? 1.0 - margin_y - h : margin_y;
    std::size_t n = points_inside(p, fx0, fx0 + w, fy0, fy0 + h);
    for (const auto& f : p.axes->fills()) {
      const double a = (f.x0 - p.x0) / (p.x1 - p.x0), b = (f.x1 - p.x0) / (p.x1 - p.x0);
      const double c0 = f.full_height ? 0.0 : (f.y0 - p.y0) / (p.y1 - p.y0);
      const double c1 = f.full_height ? 1.0 : (f.y1 - p.y0) / (p.y1 - p.y0);
      if (b >= fx0 && a <= fx0 + w && c1 >= fy0 && c0 <= fy0 + h) n += 50;
    }
    if (n < fewest) {
      fewest = n;
      chosen = c;
    }
  }
  return chosen;
}

// Tick labels through the tick policy of ticks.hpp (just enough decimals, no x10^n factor).
struct TickSteps {
  double x = 1.0, y = 1.0;
};
void tick_label(PLINT axis, PLFLT value, char* label, PLINT length, PLPointer data) {
  const auto* steps = static_cast<const TickSteps*>(data);
  const std::string s = format_tick(value, axis == PL_Y_AXIS ? steps->y : steps->x);
  std::snprintf(label, static_cast<std::size_t>(length), "%s", s.c_str());
}

// A marker as a polygon of the page's pixels around (x, y), in data units.
void draw_marker(const Panel& p, double x, double y, const MarkerStyle& s, Colours& colours) {
  const double r = std::max(1.0, 0.5 * s.size);
  const double sx = r * p.data_per_px_x(), sy = r * p.data_per_px_y();
  colours.use(s.color);
  plwidth(1);
  pllsty(1);
  auto polygon = [&](std::span<const std::array<double, 2>> unit) {
    std::vector<PLFLT> px, py;
    for (const auto& u : unit) {
      px.push_back(x + u[0] * sx);
      py.push_back(y + u[1] * sy);
    }
    if (s.filled) {
      plfill(static_cast<PLINT>(px.size()), px.data(), py.data());
    } else {
      px.push_back(px.front());
      py.push_back(py.front());
      plline(static_cast<PLINT>(px.size()), px.data(), py.data());
    }
  };
  auto segment = [&](double ax, double ay, double bx, double by) {
    const PLFLT xs[2] = {x + ax * sx, x + bx * sx}, ys[2] = {y + ay * sy, y + by * sy};
    plline(2, xs, ys);
  };
  switch (s.shape) {
    case MarkerShape::circle:
      plarc(x, y, sx, sy, 0.0, 360.0, 0.0, s.filled ? 1 : 0);
      break;
    case MarkerShape::square: {
      const std::array<std::array<double, 2>, 4> q{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
      polygon(q);
      break;
    }
    case MarkerShape::triangle_up:
    case MarkerShape::triangle_down: {
      const double d = s.shape == MarkerShape::triangle_up ? 1.0 : -1.0;
      const std::array<std::array<double, 2>, 3> t{{{0, d}, {-1, -0.8 * d}, {1, -0.8 * d}}};
      polygon(t);
      break;
    }
    case MarkerShape::cross:
      segment(-1, -1, 1, 1);
      segment(-1, 1, 1, -1);
      break;
    case MarkerShape::plus:
      segment(-1, 0, 1, 0);
      segment(0, -1, 0, 1);
      break;
  }
}

void draw_fill(const Panel& p, const Axes::Fill& f, Colours& colours) {
  double x0 = f.x0, x1 = f.x1;
  const double min_width = 2.0 * p.data_per_px_x();  // a 1 ms jam on a 0.5 s axis still shows
  if (x1 - x0 < min_width) {
    const double c = 0.5 * (x0 + x1);
    x0 = c - 0.5 * min_width;
    x1 = c + 0.5 * min_width;
  }
  // Far-off fills are cut to the window first: PLplot's integer device coordinates overflow.
  x0 = std::clamp(x0, p.x0 - (p.x1 - p.x0), p.x1 + (p.x1 - p.x0));
  x1 = std::clamp(x1, p.x0 - (p.x1 - p.x0), p.x1 + (p.x1 - p.x0));
  const double y0 = f.full_height ? p.y0 : std::clamp(f.y0, p.y0 - (p.y1 - p.y0), p.y1 + (p.y1 - p.y0));
  const double y1 = f.full_height ? p.y1 : std::clamp(f.y1, p.y0 - (p.y1 - p.y0), p.y1 + (p.y1 - p.y0));
  const PLFLT xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
  colours.use(f.style.color, f.style.alpha);
  plfill(4, xs, ys);
  if (f.style.edge) {
    colours.use(*f.style.edge);
    plwidth(1);
    pllsty(1);
    plline(5, xs, ys);
  }
}

// A series as PLplot polylines, split at non-finite values. Series of far more points than
// the panel has pixel columns are first reduced to each column's first, lowest, highest and
// last point: the line looks the same, at a fraction of the cost.
void draw_series(const Panel& p, const Axes::Line& l, Colours& colours) {
  use_line(colours, l.style);
  std::vector<PLFLT> xs, ys;
  auto flush = [&] {
    if (xs.size() > 1) plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    xs.clear();
    ys.clear();
  };
  const bool reduce = l.x.size() > 4 * static_cast<std::size_t>(p.width);
  std::size_t i = 0;
  while (i < l.x.size()) {
    if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) {
      flush();
      ++i;
      continue;
    }
    if (!reduce) {
      xs.push_back(l.x[i]);
      ys.push_back(l.y[i]);
      ++i;
      continue;
    }
    const double column = std::floor(p.px_x(l.x[i]));
    std::size_t j = i, lo = i, hi = i;
    while (j < l.x.size() && std::isfinite(l.x[j]) && std::isfinite(l.y[j]) && std::floor(p.px_x(l.x[j])) == column) {
      if (l.y[j] < l.y[lo]) lo = j;
      if (l.y[j] > l.y[hi]) hi = j;
      ++j;
    }
    std::vector<std::size_t> keep{i, std::min(lo, hi), std::max(lo, hi), j - 1};
    keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
    for (std::size_t k : keep) {
      xs.push_back(l.x[k]);
      ys.push_back(l.y[k]);
    }
    i = j;
  }
  flush();
}

// The raster resampled onto its data rectangle (area averaging when it shrinks, nearest
// pixel when it grows, so particle edges stay sharp), clipped to the plot area.
void draw_image(cv::Mat& page, const Panel& p, const Axes::Image& im) {
  const double px0 = p.px_x(std::min(im.x0, im.x1)), px1 = p.px_x(std::max(im.x0, im.x1));
  const double py0 = p.px_y(std::max(im.y0, im.y1)), py1 = p.px_y(std::min(im.y0, im.y1));
  const int w = static_cast<int>(std::lround(px1 - px0)), h = static_cast<int>(std::lround(py1 - py0));
  if (w <= 0 || h <= 0 || w > 20000 || h > 20000) return;
  const cv::Mat src(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
  cv::Mat scaled;
  const bool shrink = w < im.width || h < im.height;
  cv::resize(src, scaled, cv::Size(w, h), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_NEAREST);
  const cv::Rect dst(static_cast<int>(std::lround(px0)), static_cast<int>(std::lround(py0)), w, h);
  const cv::Rect area(static_cast<int>(std::lround(p.left)), static_cast<int>(std::lround(p.top)),
                      static_cast<int>(std::lround(p.width)), static_cast<int>(std::lround(p.height)));
  const cv::Rect visible = dst & area & cv::Rect(0, 0, page.cols, page.rows);
  if (visible.empty()) return;
  scaled(cv::Rect(visible.x - dst.x, visible.y - dst.y, visible.width, visible.height)).copyTo(page(visible));
}

// The widest y tick label of a panel [px], for one shared left margin.
double y_label_width(const Axes& ax, double area_height) {
  if (!ax.yticks_on()) return 0.0;
  const auto [y0, y1] = ax.y_range();
  const std::vector<double> yt = nice_ticks(y0, y1, std::max(3, static_cast<int>(area_height / 45)));
  const double step = yt.size() > 1 ? yt[1] - yt[0] : nice_step(y1 - y0);
  double w = 0.0;
  for (double v : yt) w = std::max(w, text_width_px(format_tick(v, step), tick_px));
  return w;
}

std::vector<Panel> layout(int width, int height, const std::string& title, const std::deque<Axes>& axes) {
  std::vector<Panel> panels(axes.size());
  const int title_h = title.empty() ? 6 : 34;
  std::vector<int> top(axes.size()), bottom(axes.size());
  int fixed_h = title_h;
  double weight = 0.0;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    panels[i].above = legend_above_height(axes[i]);
    top[i] = (axes[i].title_text().empty() ? 12 : 28) + panels[i].above;
    bottom[i] = 28 + (axes[i].xlabel_text().empty() ? 0 : 24);
    fixed_h += top[i] + bottom[i];
    weight += axes[i].relative_height();
  }
  const int free_h = std::max(40 * static_cast<int>(axes.size()), height - fixed_h - 4);
  double left = 0.0;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    panels[i].height = std::max(20.0, std::floor(free_h * axes[i].relative_height() / weight));
    left = std::max(left, y_label_width(axes[i], panels[i].height));
  }
  left = std::ceil(left) + 14 + 30;  // tick labels' gap, the rotated y label
  double y = title_h;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    Panel& p = panels[i];
    p.axes = &axes[i];
    y += top[i];
    p.left = left;
    p.top = y;
    p.width = std::max(20.0, width - left - 24.0);
    std::tie(p.x0, p.x1) = axes[i].x_range();
    std::tie(p.y0, p.y1) = axes[i].y_range();
    y += p.height + bottom[i];
  }
  return panels;
}

void draw_panel(const Panel& p, int page_w, int page_h, Colours& colours) {
  const Axes& ax = *p.axes;
  plvpor(p.left / page_w, (p.left + p.width) / page_w, 1.0 - (p.top + p.height) / page_h, 1.0 - p.top / page_h);
  plwind(p.x0, p.x1, p.y0, p.y1);

  TickSteps steps;
  const std::vector<double> xt = nice_ticks(p.x0, p.x1, std::max(3, static_cast<int>(p.width / 110)));
  steps.x = xt.size() > 1 ? xt[1] - xt[0] : nice_step(p.x1 - p.x0);
  const std::vector<double> yt = nice_ticks(p.y0, p.y1, std::max(3, static_cast<int>(p.height / 45)));
  steps.y = yt.size() > 1 ? yt[1] - yt[0] : nice_step(p.y1 - p.y0);
  plslabelfunc(tick_label, &steps);
  const std::string ybox = ax.yticks_on() ? "bcntvo" : "bc";
  set_text_height(tick_px);
  plsmaj(mm(4.0), 1.0);
  pllsty(1);
  plwidth(1);
  if (ax.grid_on()) {
    colours.use(palette::light_grey);
    plbox("g", steps.x, 0, ax.yticks_on() ? "g" : "", steps.y, 0);
  }

  for (const auto& f : ax.fills()) draw_fill(p, f, colours);
  for (const auto& h : ax.hlines()) {
    use_line(colours, h.style);
    const PLFLT xs[2] = {p.x0, p.x1}, ys[2] = {h.y, h.y};
    plline(2, xs, ys);
  }
  for (const auto& c : ax.circle_sets()) {
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      colours.use(c.style.color, c.style.alpha);
      plarc(c.x[i], c.y[i], c.r[i], c.r[i], 0.0, 360.0, 0.0, 1);
      if (c.style.edge) {
        colours.use(*c.style.edge);
        plwidth(1);
        pllsty(1);
        plarc(c.x[i], c.y[i], c.r[i], c.r[i], 0.0, 360.0, 0.0, 0);
      }
    }
  }
  for (const auto& l : ax.lines()) draw_series(p, l, colours);
  for (const auto& m : ax.markers())
    for (std::size_t i = 0; i < m.x.size(); ++i)
      if (std::isfinite(m.x[i]) && std::isfinite(m.y[i])) draw_marker(p, m.x[i], m.y[i], m.style, colours);
  set_text_height(tick_px);
  for (const auto& t : ax.texts()) {
    colours.use(t.color);
    // plptex centres the text's height on y; the Axes API puts the baseline there.
    plptex(t.x, t.y + 0.5 * tick_px * p.data_per_px_y(), 1.0, 0.0, 0.0, t.text.c_str());
  }

  if (ax.legend_corner() && !ax.legend_order().empty()) {
    const double margin_x = 8.0 / p.width, margin_y = 8.0 / p.height;
    Corner c = *ax.legend_corner();
    if (c == Corner::best) c = best_corner(p, colours, margin_x, margin_y);
    if (c == Corner::above) {
      legend(ax, colours, corner_position(c), 0.0, 4.0 / p.height, true);
    } else {
      legend(ax, colours, corner_position(c), margin_x, margin_y, true);
    }
  }

  // Frame, ticks and labels over everything inside.
  colours.use(palette::black);
  pllsty(1);
  plwidth(1);
  set_text_height(tick_px);
  plbox("bcnto", steps.x, 0, ybox.c_str(), steps.y, 0);
  if (!ax.title_text().empty()) {
    const auto [text, h] = fit_text(ax.title_text(), title_px, p.width);
    set_text_height(h);
    plmtex("t", (8.0 + p.above) / h + 0.5, 0.5, 0.5, text.c_str());
  }
  if (!ax.xlabel_text().empty()) {
    set_text_height(label_px);
    plmtex("b", (24.0 + label_px) / label_px + 0.5, 0.5, 0.5, ax.xlabel_text().c_str());
  }
  if (!ax.ylabel_text().empty()) {
    set_text_height(label_px);
    plmtex("l", (p.left - 14.0) / label_px, 0.5, 0.5, ax.ylabel_text().c_str());
  }
}

void require_memcairo() {
  std::array<const char*, 128> menu{}, names{};
  const char** m = menu.data();
  const char** d = names.data();
  int n = static_cast<int>(names.size());
  plgDevs(&m, &d, &n);
  for (int i = 0; i < n; ++i)
    if (d[i] && std::strcmp(d[i], "memcairo") == 0) return;
  throw Error("figure: PLplot has no memcairo device (Debian package plplot-driver-cairo, which scripts/deps.sh installs)");
}

// PLplot ends the process on an internal error (plexit); with the inputs checked before it is
// called that is a bug in this file, and the handler at least says where.
int on_plplot_exit(const char* message) {
  std::fprintf(stderr, "jamscope: PLplot failed while drawing a figure: %s\n", message ? message : "");
  return 1;
}

}  // namespace

cv::Mat render_figure(int width, int height, const std::string& title, const std::deque<Axes>& axes) {
  cv::Mat page(height, width, CV_8UC3, cv::Scalar(255, 255, 255));  // RGB order, as memcairo reads it
  const std::vector<Panel> panels = layout(width, height, title, axes);
  for (const Panel& p : panels)
    for (const auto& im : p.axes->images()) draw_image(page, p, im);

  const std::lock_guard<std::mutex> lock(plplot_lock());
  require_memcairo();
  PLINT stream = 0;
  plmkstrm(&stream);
  plsexit(on_plplot_exit);
  plsdev("memcairo");
  plsmem(width, height, page.data);
  plinit();
  pladv(0);
  {
    Colours colours;
    for (const Panel& p : panels) draw_panel(p, width, height, colours);
    if (!title.empty()) {
      plvpor(0.0, 1.0, 0.0, 1.0);
      plwind(0.0, 1.0, 0.0, 1.0);
      const auto [text, h] = fit_text(title, figure_title_px, width - 20.0);
      set_text_height(h);
      colours.use(palette::black);
      plptex(0.5, 1.0 - (10.0 + 0.5 * h) / height, 1.0, 0.0, 0.5, text.c_str());
    }
  }
  plend1();
  cv::Mat bgr;
  cv::cvtColor(page, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace jam::plot
