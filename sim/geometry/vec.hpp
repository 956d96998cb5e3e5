#pragma once
// Small fixed-size vectors for the solver. Eigen's fixed-size types inline to
// plain scalar code, so using them in the hot loop costs nothing.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace jam {
using Vec3 = Eigen::Vector3d;
}  // namespace jam
