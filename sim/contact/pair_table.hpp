#pragma once
// Contact constants of every species pair, filled once from the scene so the
// force loop reads one small struct per contact instead of recombining
// material properties.
#include <cstddef>
#include <vector>

#include "sim/scene/scene.hpp"

namespace jam {

struct PairParams {
  double e_star = 0.0;       // effective Young's modulus E* [Pa]
  double g_star = 0.0;       // effective shear modulus G* [Pa]
  double beta = 0.0;         // ln e / sqrt(ln^2 e + pi^2) [-], <= 0
  double friction = 0.0;     // mu [-]
  double rolling_friction = 0.0;  // mu_r [-]
  double rolling_damping = 0.0;   // eta [-]
  double work_of_adhesion = 0.0;  // w [J m-2] (already converted from gamma)
  double rolling_stiffness_factor = 3.0;
  double tangential_damping_scale = 0.0;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)
  double detach_k3 = 0.0;                 // K^3 of delta_c = -K R*^(1/3) (jkr.hpp)
  double jkr_c = 0.0;                     // sqrt(2 pi w / E*) [m^1/2]
  double jkr_pull = 0.0;                  // sqrt(8 pi w E*): adhesive force = jkr_pull a^(3/2) [N m^-3/2]
  // Friction capped on the net JKR force instead of its Hertz part, between
  // particles and on walls (contact.friction_limit).
  bool net_friction_pairs = false, net_friction_walls = false;
  // Rolling moment capped on the Hertz part instead of the net force (contact.rolling_limit).
  bool hertz_rolling_limit = false;
  // The load the "offset" caps add to the net force, per metre of R*: 2 F_pull-off / R* =
  // 3 pi w (0 for the other caps). Friction: on the contacts whose cap is on the net force.
  double friction_offset = 0.0, rolling_offset = 0.0;  // [N m-1]
};

// Species are materials: index i of Scene::materials. Walls carry a material
// too, so particle-wall contacts use the same table.
struct PairTable {
  std::size_t n = 0;
  std::vector<PairParams> table;  // n*n, symmetric
  const PairParams& operator()(int a, int b) const { return table[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)]; }
};

PairTable build_pair_table(const Scene& scene);
// Fills the derived constants of p from its primary ones.
void finish_pair_params(PairParams& p);
double work_of_adhesion(double surface_energy, AdhesionConvention convention);
double damping_ratio_from_restitution(double e);  // beta
int material_index(const Scene& scene, const std::string& name);  // -1 when absent

}  // namespace jam
