#include "sim/core/parallel.hpp"
#include "sim/core/particles.hpp"

#include <numbers>

namespace jam {

void Particles::resize(std::size_t n) {
  x.resize(n, Vec3::Zero());
  v.resize(n, Vec3::Zero());
  omega.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
  radius.resize(n, 0.0);
  mass.resize(n, 0.0);
  inv_mass.resize(n, 0.0);
  inertia.resize(n, 0.0);
  inv_inertia.resize(n, 0.0);
  inv_radius.resize(n, 0.0);
  inv_roll_mass.resize(n, 0.0);
  species.resize(n, 0);
  id.resize(n, -1);
}

namespace {
template <class T>
void permute_one(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out(order.size());
  const std::size_t m = order.size();
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
  for (std::size_t k = 0; k < m; ++k) out[k] = a[order[k]];
  a.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::size_t>& order) {
  permute_one(x, order);
  permute_one(v, order);
  permute_one(omega, order);
  permute_one(force, order);
  permute_one(torque, order);
  permute_one(radius, order);
  permute_one(mass, order);
  permute_one(inv_mass, order);
  permute_one(inertia, order);
  permute_one(inv_inertia, order);
  permute_one(inv_radius, order);
  permute_one(inv_roll_mass, order);
  permute_one(species, order);
  permute_one(id, order);
}

void add_sphere(Particles& p, std::int64_t id, const Vec3& x, const Vec3& v, const Vec3& omega, double radius,
                double density, int species) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double inertia = 0.4 * m * radius * radius;
  p.x.push_back(x);
  p.v.push_back(v);
  p.omega.push_back(omega);
  p.force.push_back(Vec3::Zero());
  p.torque.push_back(Vec3::Zero());
  p.radius.push_back(radius);
  p.mass.push_back(m);
  p.inv_mass.push_back(1.0 / m);
  p.inertia.push_back(inertia);
  p.inv_inertia.push_back(1.0 / inertia);
  p.inv_radius.push_back(1.0 / radius);
  p.inv_roll_mass.push_back(1.0 / (inertia + m * radius * radius));
  p.species.push_back(species);
  p.id.push_back(id);
}

}  // namespace jam
