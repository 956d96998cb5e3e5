#include "analysis/layer/empty_patches.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <queue>

namespace jam::layer {

namespace {

// A piece: one OpenCV component, before the merge across the y edge.
struct Piece {
  std::size_t pixels = 0;
  double sum_x = 0.0, sum_y = 0.0;  // [m]
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;  // pixel bounding box, inclusive
};

}  // namespace

PatchMap find_empty_patches(const Raster& raster) {
  PatchMap out;
  const int nx = raster.nx, ny = raster.ny;
  out.label.assign(raster.covered.size(), -1);
  if (raster.covered.empty()) return out;
  out.empty_fraction = raster.empty_fraction();

  cv::Mat empty(ny, nx, CV_8U);
  for (int j = 0; j < ny; ++j) {
    auto* row = empty.ptr<std::uint8_t>(j);
    for (int i = 0; i < nx; ++i) row[i] = raster.covered[raster.index(i, j)] ? 0 : 255;
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(empty, labels, stats, centroids, 4, CV_32S);
  // Label 0 is the covered background.
  std::vector<Piece> pieces(static_cast<std::size_t>(std::max(0, n - 1)));
  for (int c = 1; c < n; ++c) {
    Piece& p = pieces[static_cast<std::size_t>(c - 1)];
    p.pixels = static_cast<std::size_t>(stats.at<int>(c, cv::CC_STAT_AREA));
    p.i0 = stats.at<int>(c, cv::CC_STAT_LEFT);
    p.j0 = stats.at<int>(c, cv::CC_STAT_TOP);
    p.i1 = p.i0 + stats.at<int>(c, cv::CC_STAT_WIDTH) - 1;
    p.j1 = p.j0 + stats.at<int>(c, cv::CC_STAT_HEIGHT) - 1;
    // OpenCV's centroid is in pixel indices; pixel centres sit at + 1/2.
    p.sum_x = static_cast<double>(p.pixels) * (raster.region.x_min + (centroids.at<double>(c, 0) + 0.5) * raster.dx);
    p.sum_y = static_cast<double>(p.pixels) * (raster.region.y_min + (centroids.at<double>(c, 1) + 0.5) * raster.dy);
  }

  // Pieces that meet across the y edge (row 0 and row ny-1, same column):
  // the piece in row ny-1 continues above the piece in row 0 shifted by +W.
  const std::size_t m = pieces.size();
  std::vector<std::vector<std::pair<std::size_t, int>>> edges(m);  // (other, shift of other in periods)
  if (raster.region.periodic_y && ny > 1) {
    const int* bottom = labels.ptr<int>(0);
    const int* top = labels.ptr<int>(ny - 1);
    for (int i = 0; i < nx; ++i) {
      if (bottom[i] == 0 || top[i] == 0) continue;
      const auto a = static_cast<std::size_t>(bottom[i] - 1), b = static_cast<std::size_t>(top[i] - 1);
      // Seen from the bottom piece a, the top piece b lies one period lower.
      edges[a].push_back({b, -1});
      edges[b].push_back({a, +1});
    }
  }
  std::vector<std::optional<int>> shift(m);
  std::vector<std::int32_t> group_of(m, -1);
  const double W = raster.region.width;
  for (std::size_t root = 0; root < m; ++root) {
    if (shift[root]) continue;
    const auto g = static_cast<std::int32_t>(out.patches.size());
    Patch patch;
    bool wraps = false;
    std::vector<std::size_t> members;
    std::queue<std::size_t> todo;
    shift[root] = 0;
    todo.push(root);
    while (!todo.empty()) {
      const std::size_t a = todo.front();
      todo.pop();
      members.push_back(a);
      group_of[a] = g;
      for (const auto& [b, s] : edges[a]) {
        const int sb = *shift[a] + s;
        if (!shift[b]) {
          shift[b] = sb;
          todo.push(b);
        } else if (*shift[b] != sb) {
          wraps = true;  // the same piece reached at two shifts: a band round the period
        }
      }
    }
    double sum_x = 0.0, sum_y = 0.0, sin_sum = 0.0, cos_sum = 0.0;
    double ymin = 1e300, ymax = -1e300;
    int i0 = nx, i1 = -1;
    for (std::size_t a : members) {
      const Piece& p = pieces[a];
      const double off = *shift[a] * W;
      patch.pixels += p.pixels;
      sum_x += p.sum_x;
      sum_y += p.sum_y + static_cast<double>(p.pixels) * off;
      const double theta = 2.0 * std::numbers::pi * (p.sum_y / static_cast<double>(p.pixels) - raster.region.y_min) / W;
      sin_sum += static_cast<double>(p.pixels) * std::sin(theta);
      cos_sum += static_cast<double>(p.pixels) * std::cos(theta);
      i0 = std::min(i0, p.i0);
      i1 = std::max(i1, p.i1);
      ymin = std::min(ymin, raster.region.y_min + p.j0 * raster.dy + off);
      ymax = std::max(ymax, raster.region.y_min + (p.j1 + 1) * raster.dy + off);
    }
    const double count = static_cast<double>(patch.pixels);
    patch.area = count * raster.dx * raster.dy;
    patch.centroid_x = sum_x / count;
    patch.x_min = raster.region.x_min + i0 * raster.dx;
    patch.x_max = raster.region.x_min + (i1 + 1) * raster.dx;
    patch.wraps_y = wraps;
    if (wraps) {
      // No unwrapped position exists; the circular mean is the natural centre.
      patch.y_min = raster.region.y_min;
      patch.y_max = raster.region.y_min + W;
      patch.centroid_y = raster.region.y_min + W * std::atan2(sin_sum, cos_sum) / (2.0 * std::numbers::pi);
    } else {
      patch.y_min = ymin;
      patch.y_max = ymax;
      patch.centroid_y = sum_y / count;
    }
    patch.centroid_y = wrap_y(patch.centroid_y, raster.region);
    patch.aspect = (patch.x_max - patch.x_min) / (patch.y_max - patch.y_min);
    patch.touches_x_edge = i0 == 0 || i1 == nx - 1;
    out.patches.push_back(patch);
  }

  // Second moments, with each piece at the shift its patch placed it.
  struct Moments {
    double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  };
  std::vector<Moments> mom(out.patches.size());
  for (int j = 0; j < ny; ++j) {
    const int* row = labels.ptr<int>(j);
    for (int i = 0; i < nx; ++i) {
      if (row[i] == 0) continue;
      const auto piece = static_cast<std::size_t>(row[i] - 1);
      Moments& mo = mom[static_cast<std::size_t>(group_of[piece])];
      // Relative to the region's corner: small numbers, no cancellation.
      const double x = (i + 0.5) * raster.dx, y = (j + 0.5) * raster.dy + *shift[piece] * W;
      mo.n += 1.0;
      mo.sx += x;
      mo.sy += y;
      mo.sxx += x * x;
      mo.syy += y * y;
      mo.sxy += x * y;
    }
  }
  for (std::size_t g = 0; g < out.patches.size(); ++g) {
    const Moments& mo = mom[g];
    Patch& patch = out.patches[g];
    const double mx = mo.sx / mo.n, my = mo.sy / mo.n;
    // A pixel's own moment (dx^2/12) keeps one-pixel-wide patches finite.
    const double cxx = mo.sxx / mo.n - mx * mx + raster.dx * raster.dx / 12.0;
    const double cyy = mo.syy / mo.n - my * my + raster.dy * raster.dy / 12.0;
    const double cxy = mo.sxy / mo.n - mx * my;
    const double half_trace = 0.5 * (cxx + cyy);
    const double root = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
    const double l1 = half_trace + root, l2 = std::max(half_trace - root, 1e-300);
    patch.equivalent_diameter = std::sqrt(4.0 * patch.area / std::numbers::pi);
    patch.elongation = std::sqrt(l1 / l2);
    patch.orientation = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
    if (patch.orientation <= -0.5 * std::numbers::pi) patch.orientation += std::numbers::pi;
  }

  // Largest first; ties by position, so the order is reproducible.
  std::vector<std::size_t> order(out.patches.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Patch &pa = out.patches[a], &pb = out.patches[b];
    if (pa.pixels != pb.pixels) return pa.pixels > pb.pixels;
    return pa.centroid_x < pb.centroid_x;
  });
  std::vector<std::int32_t> rank(order.size());
  std::vector<Patch> sorted;
  sorted.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = static_cast<std::int32_t>(k);
    sorted.push_back(out.patches[order[k]]);
  }
  out.patches = std::move(sorted);
  for (int j = 0; j < ny; ++j) {
    const int* row = labels.ptr<int>(j);
    for (int i = 0; i < nx; ++i) {
      if (row[i] == 0) continue;
      out.label[raster.index(i, j)] = rank[static_cast<std::size_t>(group_of[static_cast<std::size_t>(row[i] - 1)])];
    }
  }
  return out;
}

}  // namespace jam::layer
