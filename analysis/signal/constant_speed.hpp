#pragma once
// When a sampled motion reaches its cruising speed. A spreading blade lifts,
// accelerates, then crosses the layer at constant speed U; a force peak
// before that is the start of the motion (the heap set moving, the lift),
// not a jam at the gap, and x = U t - th does not place it. Read from the
// samples themselves, so a dump of any code (any lift, ramp or jerk limit)
// is judged the same way.
//
// Rule: v_i = (x_{i+1} - x_i) / (t_{i+1} - t_i); U = the median of the v_i
// at or above half the largest (the cruise dominates a spreading run, and
// the ramp and any stop are left out); the start is t_i of the first i whose
// next `hold` intervals all lie within tolerance * U of U.
#include <cstddef>
#include <optional>
#include <span>

namespace jam::signal {

struct CruiseStart {
  double time = 0.0;   // [s] first sample of the cruise
  double speed = 0.0;  // [m s-1] U, the cruising speed
};

// nullopt when the samples never move forward (fewer than hold + 1 samples,
// or no interval with v > 0). Throws std::invalid_argument for sizes that
// differ, a time that does not increase, a tolerance outside (0, 1) or hold 0.
std::optional<CruiseStart> cruise_start(std::span<const double> time, std::span<const double> x,
                                        double tolerance = 0.01, std::size_t hold = 3);

}  // namespace jam::signal
