#pragma once
// What `jamscope repose` writes (docs/calibration.md): repose.json (SI, angles in degrees
// under *_deg keys), the surface profile per direction as CSV, the profile with its fitted
// lines as a PNG, and a page with the same figure, interactive, in the reports' style.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/repose/repose_angle.hpp"

namespace jam::repose {

struct FrameInfo {
  std::size_t index = 0;  // the particle frame measured
  std::size_t frames = 0; // frames in the dump
  double time = 0.0;      // [s]
};

nlohmann::json repose_json(const Repose& r, const FrameInfo& frame);
// direction,r,height,count,in_fit: one row per bin and direction [m].
std::string repose_profile_csv(const Repose& r);
std::vector<std::uint8_t> repose_profile_png(const Repose& r);
// The page: the measured numbers, the directions' table, the static figure and the
// interactive one (a note in its place without Debian's libjs-vega).
std::string repose_page(const Repose& r, const FrameInfo& frame, const std::vector<std::uint8_t>& png);

}  // namespace jam::repose
