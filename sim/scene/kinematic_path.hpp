#pragma once
// A prescribed rigid-body translation: piecewise-linear velocity segments.
// Within a segment the velocity goes linearly from v_begin to v_end (constant
// acceleration); outside every segment the body is at rest. The position is the
// exact integral, so the blade timeline (lift, ramp, constant speed) is
// reproduced without integration error.
#include <limits>
#include <vector>

#include "sim/geometry/vec.hpp"

namespace jam {

struct PathSegment {
  double t_begin = 0.0;                                   // [s]
  double t_end = std::numeric_limits<double>::infinity();  // [s]
  Vec3 v_begin = Vec3::Zero();                            // [m s-1]
  Vec3 v_end = Vec3::Zero();                              // [m s-1]
};

struct KinematicPath {
  std::vector<PathSegment> segments;  // sorted by t_begin, not overlapping

  Vec3 velocity(double t) const;
  Vec3 displacement(double t) const;  // from t = -inf (rest) to t
};

}  // namespace jam
