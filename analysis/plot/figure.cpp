// plot::Figure's data side: what each call records, the fitted ranges, and the PNG written
// from figure_render's page.
#include "analysis/plot/figure.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <system_error>

#include "analysis/plot/figure_render.hpp"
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

// zlib's default level: about half the size of OpenCV's fastest default, for
// a few milliseconds more on a figure.
std::vector<int> png_params() { return {cv::IMWRITE_PNG_COMPRESSION, 6}; }

}  // namespace

std::vector<std::uint8_t> Figure::encode_png() const {
  const cv::Mat img = render_figure(width_, height_, title_, axes_);
  std::vector<std::uint8_t> buf;
  if (!cv::imencode(".png", img, buf, png_params())) throw IoError("figure: PNG encoding failed");
  return buf;
}

void Figure::save_png(const std::string& path) const {
  namespace fs = std::filesystem;
  const cv::Mat img = render_figure(width_, height_, title_, axes_);
  // The temporary keeps the .png ending: imwrite picks the codec by it.
  schema::write_through_temporary(
      path, "PNG",
      [&](const fs::path& tmp) {
        if (!cv::imwrite(tmp.string(), img, png_params())) throw IoError("imwrite failed");
      },
      true);
}

}  // namespace jam::plot
