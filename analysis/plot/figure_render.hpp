#pragma once
// Inside plot/ only: a Figure's title and panels drawn into a BGR image (PLplot; see the .cpp).
#include <deque>
#include <opencv2/core.hpp>
#include <string>

#include "analysis/plot/figure.hpp"

namespace jam::plot {

cv::Mat render_figure(int width, int height, const std::string& title, const std::deque<Axes>& axes);

}  // namespace jam::plot
