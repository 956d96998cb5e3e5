#pragma once
// Particle state as a structure of arrays: each property is one contiguous
// array, so the force loop streams only what it reads. Index i is the internal
// slot, which the neighbour search re-orders for locality; `id` is the stable
// identity that outputs use.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/geometry/vec.hpp"

namespace jam {

struct Particles {
  std::vector<Vec3> x;       // position [m]
  std::vector<Vec3> v;       // velocity [m s-1]
  std::vector<Vec3> omega; // angular velocity [rad s-1]
  std::vector<Vec3> force; // force [N]
  std::vector<Vec3> torque; // torque [N m]
  std::vector<double> radius;       // [m]
  std::vector<double> mass;         // [kg]
  std::vector<double> inv_mass;     // [kg-1]; 0 freezes translation
  std::vector<double> inertia;      // [kg m2] (solid sphere 2/5 m r^2)
  std::vector<double> inv_inertia;  // [kg-1 m-2]; 0 freezes rotation
  // Reciprocals the contact law combines pairwise (1/R* = 1/r_i + 1/r_j, ...),
  // stored so that a contact needs one division for all its reduced quantities.
  std::vector<double> inv_radius;     // [m-1]
  std::vector<double> inv_roll_mass;  // 1 / (I + m r^2): rotation about a contact point [kg-1 m-2]
  std::vector<int> species;         // index into the material table
  std::vector<std::int64_t> id;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // new[i] = old[order[i]] for every array; order may drop entries.
  void permute(const std::vector<std::size_t>& order);
};

// Appends a solid sphere of the given density.
void add_sphere(Particles& p, std::int64_t id, const Vec3& x, const Vec3& v, const Vec3& omega, double radius,
                double density, int species);

}  // namespace jam
