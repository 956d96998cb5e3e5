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
}  // namespace

void Particles::permute(const std::vector<std::size_t>& order) {
  gather_rows(x, order);
  gather_rows(v, order);
  gather_rows(omega, order);
  gather_rows(force, order);
  gather_rows(torque, order);
  gather_rows(radius, order);
  gather_rows(mass, order);
  gather_rows(inv_mass, order);
  gather_rows(inertia, order);
  gather_rows(inv_inertia, order);
  gather_rows(inv_radius, order);
  gather_rows(inv_roll_mass, order);
  gather_rows(species, order);
  gather_rows(id, order);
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
