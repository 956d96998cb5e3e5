#pragma once
// A scene is plain data: what a config file describes, before any derived
// quantity (pair tables, cell grids, histories) is built from it. Scenes are
// loaded from TOML (scene_toml.hpp), written by case builders, or filled in
// directly by tests.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/capture_settings.hpp"
#include "sim/scene/kinematic_path.hpp"
#include "sim/geometry/vec.hpp"

namespace jam {

struct MaterialSpec {
  std::string name;
  double density = 0.0;         // [kg m-3]
  double youngs_modulus = 0.0;  // [Pa]
  double poisson_ratio = 0.0;   // [-]
};

// Contact parameters of one pair of materials. A pair not listed uses
// Scene::default_interaction ("unless specified, particle-wall parameters equal
// particle-particle ones").
struct InteractionSpec {
  std::string material_a, material_b;  // empty for the default interaction
  double friction = 0.5;               // sliding friction mu [-]
  double restitution = 0.7;            // e in (0, 1] [-]
  double rolling_friction = 0.0;       // mu_r [-]; 0 switches rolling resistance off
  double rolling_damping = 0.3;        // eta [-], rolling viscous damping ratio (Ai et al. 2011)
  double surface_energy = 0.0;         // gamma [J m-2]; 0 gives pure Hertz
};

enum class AdhesionConvention {
  edem,              // work of adhesion w = 2*gamma (EDEM's JKR surface energy)
  work_of_adhesion,  // w = gamma: the given value is the work of adhesion itself (default)
};

// "edem", "work_of_adhesion"; nullopt for another word.
inline std::optional<AdhesionConvention> parse_adhesion_convention(const std::string& word) {
  if (word == "edem") return AdhesionConvention::edem;
  if (word == "work_of_adhesion") return AdhesionConvention::work_of_adhesion;
  return std::nullopt;
}
inline const char* adhesion_convention_name(AdhesionConvention a) {
  return a == AdhesionConvention::edem ? "edem" : "work_of_adhesion";
}

// Which normal force caps the Coulomb friction |F_t| <= mu F under adhesion.
// The default is the positive part of the net JKR force: EDEM's help has its JKR
// friction depend on "the positive repulsive part of JKR normal force", LIGGGHTS
// caps on |F_n| with the cohesion included, and only this cap lets the paper's
// heap slip on the smooth plate (docs/solver.md, "Friction limit").
enum class FrictionLimit {
  hertz,         // the repulsive Hertz term alone (model-notes.md's reading; a contact at rest holds a large shear)
  net,           // max(net JKR force, 0) on every contact (default)
  net_on_walls,  // the net JKR force on wall contacts (base, blade), the Hertz term between particles
  offset,        // |net JKR force + 2 F_pull-off| on every contact (Thornton and Yin 1991; LAMMPS's
                 // pair granular jkr and EDEM-like codes that shift the Coulomb cone by the adhesion)
};

// "hertz", "net", "net_on_walls", "offset"; nullopt for another word.
inline std::optional<FrictionLimit> parse_friction_limit(const std::string& word) {
  if (word == "hertz") return FrictionLimit::hertz;
  if (word == "net") return FrictionLimit::net;
  if (word == "net_on_walls") return FrictionLimit::net_on_walls;
  if (word == "offset") return FrictionLimit::offset;
  return std::nullopt;
}
inline const char* friction_limit_name(FrictionLimit f) {
  return f == FrictionLimit::hertz ? "hertz" : f == FrictionLimit::net ? "net" : f == FrictionLimit::offset ? "offset" : "net_on_walls";
}

// Which normal force caps the rolling moment |M_r| <= mu_r R_r F under adhesion.
enum class RollingLimit {
  net,    // the net JKR elastic force (model-notes.md "|F_n|"): no rolling resistance at zero net load
  hertz,  // the repulsive Hertz part: an adhesive contact at zero net load keeps its contact
          // area and resists rolling (Dominik and Tielens 1995), as the friction cap assumes
  offset, // |net JKR force + 2 F_pull-off|: LAMMPS's pair granular jkr with rolling sds
};

// "net", "hertz", "offset"; nullopt for another word.
inline std::optional<RollingLimit> parse_rolling_limit(const std::string& word) {
  if (word == "net") return RollingLimit::net;
  if (word == "hertz") return RollingLimit::hertz;
  if (word == "offset") return RollingLimit::offset;
  return std::nullopt;
}
inline const char* rolling_limit_name(RollingLimit r) {
  return r == RollingLimit::net ? "net" : r == RollingLimit::hertz ? "hertz" : "offset";
}

// The defaults are the choices that reproduce the paper's calibration, its 42 degree
// funnel heap, with the paper's Gamma and mu_r (docs/calibration.md): Gamma read as the
// work of adhesion and the rolling moment capped on the offset force. EDEM's reading
// (w = 2 Gamma) arches the sand in the funnel; the net cap gives 38 degrees.
struct ContactModelSpec {
  AdhesionConvention adhesion_convention = AdhesionConvention::work_of_adhesion;
  FrictionLimit friction_limit = FrictionLimit::net;
  RollingLimit rolling_limit = RollingLimit::offset;
  double rolling_stiffness_factor = 3.0;  // k_r = factor * k_n * mu_r^2 * R_r^2 (paper Eq. 6; LIGGGHTS 2.25)
};

struct ParticleSpec {
  std::int64_t id = -1;  // -1: assigned in file order
  Vec3 position = Vec3::Zero();          // [m]
  Vec3 velocity = Vec3::Zero();          // [m s-1]
  Vec3 angular_velocity = Vec3::Zero();  // [rad s-1]
  double radius = 0.0;                   // [m]
  std::string material;
};

enum class WallKind { plane, block, rough_plane, cone };

struct WallSpec {
  WallKind kind = WallKind::plane;
  std::string name;      // "base", "blade", ... (base and blade have dump ids -1 and -2)
  std::string material;
  // plane: a point on it and the normal pointing into the particles' side;
  // cone: the centre of its lower circle (the axis is vertical, +z)
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3(0, 0, 1);
  // block: axis-aligned box at t = 0, then moved by `motion` (a cone's too)
  Vec3 lower = Vec3::Zero();
  Vec3 upper = Vec3::Zero();
  KinematicPath motion;
  // rough_plane: fixed overlapping spherical caps whose tops reach z = top_z;
  // they cover the whole x range of the domain and the periodic y width.
  double top_z = 0.0;         // [m]
  double cap_radius = 0.0;    // [m]
  double cap_spacing = 0.0;   // [m], square lattice pitch (< 2*cap_radius: caps overlap)
  double cap_jitter = 0.0;    // [m], random lateral offset of each cap (0: regular lattice)
  std::uint64_t cap_seed = 1;  // seed of the jitter
  // cone: an open, thin conical shell (a funnel, or a cylinder when the radii are equal)
  // from the circle of lower_radius at point.z to the circle of upper_radius at
  // point.z + height, moved by `motion` (none: static). Particles touch either face and
  // both rims.
  double lower_radius = 0.0;  // [m]
  double upper_radius = 0.0;  // [m]
  double height = 0.0;        // [m]
};

struct DomainSpec {
  Vec3 lower = Vec3::Zero();  // [m]
  Vec3 upper = Vec3::Zero();  // [m]; y is periodic with width upper.y - lower.y
};

// Largest time step accepted without force_time_step, as a fraction of the Rayleigh time
// (make_world; a spreading case checks its own before any work).
inline constexpr double kMaxTimeStepFraction = 0.35;

struct RunSpec {
  double time_step = 0.0;        // [s]; 0: automatic, time_step_fraction * Rayleigh time
  double time_step_fraction = 0.2;
  bool force_time_step = false;  // allow a time step above the safe bound
  double duration = 0.0;         // [s]
  double output_interval = 0.0;  // [s]; 0: only the final state
  Vec3 gravity = Vec3(0, 0, -9.81);  // [m s-2]
  int threads = 0;               // 0: OpenMP default
  double skin = 0.0;             // Verlet skin [m]; 0: automatic (a fraction of the smallest radius)
  std::uint64_t seed = 1;
};

struct Scene {
  std::string source_file;  // for messages; "<string>" when parsed from memory
  std::string source_text;  // the full input, stored with every dump
  DomainSpec domain;
  RunSpec run;
  CaptureSettings capture;  // [output.capture]; off by default
  ContactModelSpec contact;
  std::vector<MaterialSpec> materials;
  InteractionSpec default_interaction;
  std::vector<InteractionSpec> interactions;
  std::vector<WallSpec> walls;
  std::vector<ParticleSpec> particles;
};

}  // namespace jam
