#include "sim/scene/capture_settings.hpp"

#include <cmath>

#include "sim/schema/number_text.hpp"

namespace jam {

std::vector<std::string> check_capture_settings(const CaptureSettings& s) {
  std::vector<std::string> out;
  const auto bad = [&](const char* key, const std::string& what, double v) {
    out.push_back(std::string(key) + ": expected " + what + ", got " + schema::number_text(v));
  };
  if (!(std::isfinite(s.interval) && s.interval >= 0.0)) bad("capture_interval", "a duration >= 0 [s] (0: off)", s.interval);
  if (!s.enabled()) return out;
  if (!(std::isfinite(s.sigmas) && s.sigmas > 0.0)) bad("capture_sigmas", "a number > 0", s.sigmas);
  if (!(std::isfinite(s.off_sigmas) && s.off_sigmas >= 0.0 && s.off_sigmas <= s.sigmas))
    bad("capture_off_sigmas", "a number in [0, capture_sigmas]", s.off_sigmas);
  if (!(std::isfinite(s.pre) && s.pre >= 0.0)) bad("capture_pre", "a duration >= 0 [s]", s.pre);
  if (!(std::isfinite(s.post) && s.post >= 0.0)) bad("capture_post", "a duration >= 0 [s]", s.post);
  if (!(std::isfinite(s.baseline_span) && s.baseline_span >= 8.0 * s.interval))
    bad("capture_baseline_span", "a duration of at least 8 capture intervals [s]", s.baseline_span);
  return out;
}

}  // namespace jam
