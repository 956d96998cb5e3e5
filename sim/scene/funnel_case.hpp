#pragma once
// The funnel test of the paper's calibration ("the same static response angle
// (42 deg.) using the funnel method") as data: the paper's sand fills a conical
// steel funnel closed by a trapdoor, the trapdoor drops, the sand runs out onto
// the base and forms a heap whose angle of repose analysis/repose measures.
// build_funnel_scene turns these inputs into a Scene; docs/calibration.md gives
// the geometry and why it was chosen.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/psd.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam {

// How the fill leaves the funnel.
enum class FunnelMethod {
  gate,  // a trapdoor under the outlet drops away; the sand runs out onto the base
  lift,  // the funnel stands on the base and is raised at lift_speed to outlet_height:
         // the sand slumps out below it (a lifted funnel, or a cylinder at 90 degrees)
};

struct FunnelCase {
  std::string preset = "funnel";
  FunnelMethod method = FunnelMethod::gate;
  // Funnel [m], [deg]: a Hall flowmeter's orifice and cone (ASTM B213) by default.
  double outlet_diameter = 2.5e-3;
  double wall_angle_deg = 60.0;    // funnel wall to the horizontal; 90: a cylinder
  double outlet_height = 0.0;      // outlet above the base top (lift: at the end); 0: above the steepest heap
  double lift_speed = 0.02;        // lift: the funnel rises at this speed [m s-1]
  double fill_margin = 1.4;        // funnel volume over the poured bulk volume (0: no funnel walls above the fill)
  BaseType base = BaseType::rough;
  double cap_radius = 250e-6;      // the spreading case's rough base (Ra about 3.1 um)
  double cap_spacing = 133.6e-6;
  // Sand
  int particles = 5000;
  double particle_density = 2650.0;  // [kg m-3]
  std::vector<SizeClass> psd = paper_psd();
  // Timeline [s]
  double fill_time = 0.03;         // the closed funnel's fill settles
  double gate_speed = 1.0;         // the trapdoor drops at this speed [m s-1]
  double max_time = 1.0;           // the run stops here if the heap never comes to rest
  // At rest: the rest_quantile of the speeds of the heap's particles (those that reach
  // the base through contacts) and the falling ones is below rest_speed sqrt(g D50);
  // grains that stay in the funnel are left out. Speeds, not the mean kinetic energy: a spin about a contact
  // normal meets no torque in EPSD2 and would never decay. A quantile: one grain that
  // rolls on over the base must not hold the run.
  double rest_speed = 0.01;
  double rest_quantile = 0.99;
  double frame_interval = 5e-3;    // particle frames; the rest test runs on them
  // Materials and contact law (paper Table 1; funnel and trapdoor 316L, the blade's steel)
  double wall_youngs_modulus = 193e9, wall_poisson_ratio = 0.3, wall_density = 7980.0;
  double friction = 0.65, wall_friction = 0.44, restitution = 0.7, rolling_friction = 0.8, rolling_damping = 0.3,
         surface_energy = 8.0e-3;
  ContactModelSpec contact;  // the model choices (scene.hpp)
  std::uint64_t seed = 1;
};

// "funnel" (the calibration run, trapdoor), "funnel-lift" (the same sand in a lifted
// funnel) or "funnel-smoke" (a few hundred particles, for tests); throws ConfigError
// for another name.
FunnelCase funnel_preset(const std::string& name);

// Derived geometry [m] and times [s].
struct FunnelLayout {
  double d50 = 0.0, d_max = 0.0;     // number-based median and largest diameter of the sample
  double expected_radius = 0.0;     // heap base radius at 35 deg (a wide guess, for the base's size)
  double outlet_height = 0.0;       // outlet above the base top
  double funnel_height = 0.0, upper_radius = 0.0;
  double box_width = 0.0;           // square base, periodic in y
  double gate_open_time = 0.0;     // the trapdoor drops, or the lift starts
  double release_end_time = 0.0;   // the lift ends (gate: = gate_open_time)
  double centre_x = 0.0, centre_y = 0.0;
};
FunnelLayout funnel_layout(const FunnelCase& c);

// Clear ConfigError before any work.
void check_funnel_case(const FunnelCase& c);

// Base (rough caps or a plane, named "base"), the funnel (a cone, "funnel"), for the
// gate method the trapdoor (a block, "gate"), and the particles deposited in the closed
// funnel.
Scene build_funnel_scene(const FunnelCase& c);

// The rest test's speed [m s-1]: rest_speed sqrt(g D50).
double funnel_rest_speed(const FunnelCase& c);

const char* funnel_method_name(FunnelMethod m);
std::optional<FunnelMethod> parse_funnel_method(const std::string& word);

}  // namespace jam
