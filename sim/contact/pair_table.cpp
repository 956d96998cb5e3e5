#include "sim/contact/pair_table.hpp"

#include <cmath>

#include "sim/contact/jkr.hpp"
#include <numbers>

namespace jam {

double work_of_adhesion(double surface_energy, AdhesionConvention convention) {
  // EDEM writes F = 4E*a^3/(3R*) - 4 sqrt(pi gamma E*) a^(3/2), i.e. JKR with w = 2 gamma.
  return convention == AdhesionConvention::edem ? 2.0 * surface_energy : surface_energy;
}

double damping_ratio_from_restitution(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

int material_index(const Scene& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {
const InteractionSpec& interaction_for(const Scene& s, const std::string& a, const std::string& b) {
  for (const auto& it : s.interactions)
    if ((it.material_a == a && it.material_b == b) || (it.material_a == b && it.material_b == a)) return it;
  return s.default_interaction;
}
}  // namespace

void finish_pair_params(PairParams& p) {
  p.tangential_damping_scale = std::sqrt(4.0 * p.g_star / p.e_star);
  p.detach_k3 = jkr_detach_coefficient_cubed(p.e_star, p.work_of_adhesion);
  p.jkr_c = std::sqrt(2.0 * std::numbers::pi * p.work_of_adhesion / p.e_star);
  p.jkr_pull = std::sqrt(8.0 * std::numbers::pi * p.work_of_adhesion * p.e_star);
}

PairTable build_pair_table(const Scene& scene) {
  PairTable t;
  t.n = scene.materials.size();
  t.table.resize(t.n * t.n);
  for (std::size_t i = 0; i < t.n; ++i) {
    for (std::size_t j = 0; j < t.n; ++j) {
      const auto& mi = scene.materials[i];
      const auto& mj = scene.materials[j];
      const auto& it = interaction_for(scene, mi.name, mj.name);
      PairParams& p = t.table[i * t.n + j];
      const double ni = mi.poisson_ratio, nj = mj.poisson_ratio;
      p.e_star = 1.0 / ((1.0 - ni * ni) / mi.youngs_modulus + (1.0 - nj * nj) / mj.youngs_modulus);
      p.g_star = 1.0 / (2.0 * (2.0 - ni) * (1.0 + ni) / mi.youngs_modulus +
                        2.0 * (2.0 - nj) * (1.0 + nj) / mj.youngs_modulus);
      p.beta = damping_ratio_from_restitution(it.restitution);
      p.friction = it.friction;
      p.rolling_friction = it.rolling_friction;
      p.rolling_damping = it.rolling_damping;
      p.work_of_adhesion = work_of_adhesion(it.surface_energy, scene.contact.adhesion_convention);
      p.rolling_stiffness_factor = scene.contact.rolling_stiffness_factor;
      const FrictionLimit fl = scene.contact.friction_limit;
      p.net_friction_pairs = fl == FrictionLimit::net || fl == FrictionLimit::offset;
      p.net_friction_walls = fl != FrictionLimit::hertz;
      p.hertz_rolling_limit = scene.contact.rolling_limit == RollingLimit::hertz;
      const double two_pull_off_per_r = 3.0 * std::numbers::pi * p.work_of_adhesion;
      p.friction_offset = fl == FrictionLimit::offset ? two_pull_off_per_r : 0.0;
      p.rolling_offset = scene.contact.rolling_limit == RollingLimit::offset ? two_pull_off_per_r : 0.0;
      finish_pair_params(p);
    }
  }
  return t;
}

}  // namespace jam
