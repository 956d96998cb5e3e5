#pragma once
// A small plotting module for the analysis' figures: a Figure of one or more
// axes panels stacked top to bottom, each with linear axes, nice ticks,
// polylines, markers, shaded x-spans, boxes, a legend, a title and axis
// labels, drawn by PLplot (figure_render.cpp) and written as PNG.
//
// Units: the module plots numbers as given. The caller converts SI values to
// the units of the labels (N -> mN, s -> ms) before handing them over, so
// files stay SI and figures stay readable.
//
// Text is UTF-8, drawn by cairo and pango in the system's sans font, so "µm"
// and "σ" can be written as such. A title too wide for its panel is drawn
// smaller, and cut with "..." if it still does not fit.
//
// Drawing order within a panel, whatever the order of the calls: spans and
// boxes (so they never hide data), then lines, then markers, then the legend.
// Within each kind, the order of the calls.
//
// No PLplot or OpenCV type appears here: the rendering lives in figure_render.cpp.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace jam::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

// Okabe-Ito colours: distinguishable with the common colour-vision deficiencies.
namespace palette {
inline constexpr Color black{0, 0, 0};
inline constexpr Color grey{120, 120, 120};
inline constexpr Color light_grey{225, 225, 225};
inline constexpr Color orange{230, 159, 0};
inline constexpr Color sky_blue{86, 180, 233};
inline constexpr Color green{0, 158, 115};
inline constexpr Color yellow{240, 228, 66};
inline constexpr Color blue{0, 114, 178};
inline constexpr Color vermillion{213, 94, 0};
inline constexpr Color purple{204, 121, 167};
}  // namespace palette

enum class Dash { solid, dashed, dotted };
enum class MarkerShape { circle, square, triangle_up, triangle_down, cross, plus };
// best: the corner whose legend box hides the fewest data points and spans
// (ties in the order upper right, upper left, lower right, lower left).
// above: outside the plot area, centred between the panel's title and its top.
enum class Corner { upper_right, upper_left, lower_right, lower_left, best, above };

struct LineStyle {
  Color color = palette::blue;
  int width = 1;  // [px]
  Dash dash = Dash::solid;
};

struct MarkerStyle {
  MarkerShape shape = MarkerShape::circle;
  Color color = palette::black;
  int size = 7;  // [px] across
  bool filled = true;
};

struct FillStyle {
  Color color = palette::sky_blue;
  double alpha = 0.3;         // 0 transparent .. 1 opaque
  std::optional<Color> edge;  // outline, none by default
};

class Axes {
 public:
  // A polyline through (x[i], y[i]); a non-finite value breaks the line there.
  // x and y must have the same size (std::invalid_argument otherwise).
  Axes& plot(std::span<const double> x, std::span<const double> y, const LineStyle& style,
             std::string label = {});
  // A horizontal line across the whole panel at y.
  Axes& hline(double y, const LineStyle& style, std::string label = {});
  Axes& scatter(std::span<const double> x, std::span<const double> y, const MarkerStyle& style,
                std::string label = {});
  // A band over x0..x1 across the panel's full height.
  Axes& xspan(double x0, double x1, const FillStyle& style, std::string label = {});
  // A rectangle in data coordinates.
  Axes& box(double x0, double y0, double x1, double y1, const FillStyle& style,
            std::string label = {});
  // An RGB raster (rows top to bottom, width x height x 3 bytes) stretched
  // over the data rectangle [x0, x1] x [y0, y1], drawn under everything else
  // but the grid. std::invalid_argument when the bytes do not match the size.
  Axes& image(double x0, double y0, double x1, double y1, int width, int height,
              std::vector<std::uint8_t> rgb);
  // Circles of radius r[i] in data units around (x[i], y[i]) (ellipses when
  // the panel's x and y scales differ), filled and outlined as `style` says;
  // drawn with the lines, in call order. Sizes must match.
  Axes& circles(std::span<const double> x, std::span<const double> y, std::span<const double> r,
                const FillStyle& style);
  // Text with its lower left corner at (x, y) in data coordinates.
  Axes& text(double x, double y, std::string text, Color color = palette::black);

  Axes& title(std::string t);
  Axes& xlabel(std::string t);
  Axes& ylabel(std::string t);
  // Fixed limits; without them the panel fits its data (x tight, y with 5 % room).
  Axes& xlim(double lo, double hi);
  Axes& ylim(double lo, double hi);
  // A legend of every labelled item, in the order of the calls, in `columns`
  // columns (filled top to bottom) so a wide, flat legend can sit above the data.
  Axes& legend(Corner where = Corner::upper_right, int columns = 1);
  Axes& grid(bool on);
  // Off: no y ticks or tick labels (an image or a colour bar needs none).
  Axes& yticks(bool on);

  // The limits the panel will be drawn with (fixed, or fitted to the data).
  std::pair<double, double> x_range() const;
  std::pair<double, double> y_range() const;

  struct Line {
    std::vector<double> x, y;
    LineStyle style;
    std::string label;
  };
  struct HLine {
    double y;
    LineStyle style;
    std::string label;
  };
  struct Markers {
    std::vector<double> x, y;
    MarkerStyle style;
    std::string label;
  };
  struct Fill {
    double x0, y0, x1, y1;
    bool full_height;  // an xspan: y0/y1 unused
    FillStyle style;
    std::string label;
  };
  struct Text {
    double x, y;
    std::string text;
    Color color;
  };
  struct Circles {
    std::vector<double> x, y, r;
    FillStyle style;
  };
  struct Image {
    double x0, y0, x1, y1;
    int width, height;
    std::vector<std::uint8_t> rgb;
  };
  enum class Kind { line, hline, markers, fill };

  // Read by the renderer.
  const std::vector<Line>& lines() const { return lines_; }
  const std::vector<HLine>& hlines() const { return hlines_; }
  const std::vector<Markers>& markers() const { return markers_; }
  const std::vector<Fill>& fills() const { return fills_; }
  const std::vector<Text>& texts() const { return texts_; }
  const std::vector<Image>& images() const { return images_; }
  const std::vector<Circles>& circle_sets() const { return circles_; }
  // Labelled items in call order: (kind, index into that kind's list).
  const std::vector<std::pair<Kind, std::size_t>>& legend_order() const { return legend_order_; }
  const std::string& title_text() const { return title_; }
  const std::string& xlabel_text() const { return xlabel_; }
  const std::string& ylabel_text() const { return ylabel_; }
  std::optional<Corner> legend_corner() const { return legend_; }
  std::size_t legend_columns() const { return legend_columns_; }
  bool grid_on() const { return grid_; }
  bool yticks_on() const { return yticks_; }
  double relative_height() const { return relative_height_; }

  explicit Axes(double relative_height) : relative_height_(relative_height) {}

 private:
  std::vector<Line> lines_;
  std::vector<HLine> hlines_;
  std::vector<Markers> markers_;
  std::vector<Fill> fills_;
  std::vector<Text> texts_;
  std::vector<Image> images_;
  std::vector<Circles> circles_;
  std::vector<std::pair<Kind, std::size_t>> legend_order_;
  std::string title_, xlabel_, ylabel_;
  std::optional<std::pair<double, double>> xlim_, ylim_;
  std::optional<Corner> legend_;
  std::size_t legend_columns_ = 1;
  bool grid_ = true;
  bool yticks_ = true;
  double relative_height_ = 1.0;
};

class Figure {
 public:
  // Size of the image [px]; std::invalid_argument below 200 x 150.
  explicit Figure(int width = 1200, int height = 800);

  // A new panel below the existing ones; panels share the height in
  // proportion to relative_height (> 0). The reference stays valid for the
  // Figure's lifetime.
  Axes& add_axes(double relative_height = 1.0);
  Figure& title(std::string t);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t axes_count() const { return axes_.size(); }

  // The rendered image as PNG bytes.
  std::vector<std::uint8_t> encode_png() const;
  // Renders and writes a PNG to `path`, atomically: into a temporary file in
  // the same folder, then renamed over `path`, so a reader never sees half an
  // image and a failure leaves any previous file in place. Throws jam::IoError
  // naming the path.
  void save_png(const std::string& path) const;

 private:
  int width_, height_;
  std::string title_;
  std::deque<Axes> axes_;  // deque: references survive add_axes
};

}  // namespace jam::plot
