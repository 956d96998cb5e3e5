#include "analysis/layer/coverage_png.hpp"

#include <opencv2/imgcodecs.hpp>
#include <string>

#include "sim/schema/errors.hpp"

namespace jam::layer {

std::vector<std::uint8_t> encode_coverage_png(const Raster& r) {
  cv::Mat m(r.ny, r.nx, CV_8U);
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) m.at<std::uint8_t>(j, i) = r.covered[r.index(i, j)] ? 255 : 0;
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", m, png, {cv::IMWRITE_PNG_BILEVEL, 1}))
    throw IoError("layer_mask.png: PNG encoding failed");
  return png;
}

CoverageMask read_coverage_png(const std::filesystem::path& file, int nx, int ny) {
  const cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) throw IoError(file.string() + ": cannot read it as a PNG image");
  if (m.type() != CV_8U) throw IoError(file.string() + ": expected one 8-bit grey channel (the coverage mask)");
  if (m.cols != nx || m.rows != ny)
    throw IoError(file.string() + ": expected " + std::to_string(nx) + " x " + std::to_string(ny) +
                  " pixels (summary.json layer.image_size), got " + std::to_string(m.cols) + " x " +
                  std::to_string(m.rows));
  CoverageMask c;
  c.nx = nx;
  c.ny = ny;
  c.covered.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      c.covered[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)] =
          m.at<std::uint8_t>(j, i) >= 128 ? 1 : 0;
  return c;
}

}  // namespace jam::layer
