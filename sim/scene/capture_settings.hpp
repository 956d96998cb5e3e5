#pragma once
// The settings of jam-triggered contact capture (sim/output/capture_trigger.hpp says how the
// trigger works): part of what a run writes, like the output intervals, so the scene and the
// spreading case carry them. Off unless an interval is set.
#include <cstdint>
#include <string>
#include <vector>

namespace jam {

struct CaptureSettings {
  double interval = 0.0;        // [s] cadence of the dense frames and of the trigger's samples; 0: off
  double sigmas = 5.0;          // a capture starts at force - baseline > sigmas x noise
  double off_sigmas = 2.0;      // and holds while it stays above off_sigmas x noise
  double pre = 0.5e-3;          // [s] frames kept from before the rise
  double post = 0.5e-3;         // [s] frames kept after the fall
  double baseline_span = 0.1;   // [s] window of the running median
  bool enabled() const { return interval > 0.0; }
};

// What a dense frame was kept for (/contacts/capture in the dump).
enum class CaptureCode : std::int32_t { scheduled = 0, before_rise = 1, above_threshold = 2, after_fall = 3 };

// Names the setting ("capture_interval", ...) and what is wrong; empty when usable.
std::vector<std::string> check_capture_settings(const CaptureSettings& s);

}  // namespace jam
