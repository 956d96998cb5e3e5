#pragma once
// The spreading case of the paper (Section 2) as data: a cohesive heap of the
// paper's sand in front of a steel blade, which lifts to the gap height,
// accelerates to the spreading speed and spreads the heap over a rough or
// smooth base. build_spreading_scene turns these inputs into a Scene; presets
// give sizes for a smoke test, a quick look and the paper's full case.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/scene/capture_settings.hpp"
#include "sim/scene/psd.hpp"
#include "sim/scene/scene.hpp"

namespace jam {

enum class BaseType { rough, smooth };

struct SpreadingCase {
  std::string preset = "quick";
  // Geometry [m]
  double width = 3e-3;             // periodic y
  double gap_height = 400e-6;      // blade bottom above the base top after the lift
  BaseType base = BaseType::rough;
  // Rough base: caps of this radius on this pitch give Ra ~ 3.1 um (paper: about 3.2 um).
  // Caps larger than the particles keep each contact close to the flat facet of an
  // EDEM geometry (R* = 0.78 r for a 140 um particle; 50 um caps gave 0.42 r and half
  // the adhesion per contact, and a rough base that held fewer particles than a plane).
  double cap_radius = 250e-6;
  double cap_spacing = 133.6e-6;
  double blade_thickness = 1e-3;   // along x
  double spread_length = 8e-3;     // distance the blade travels at constant speed
  double base_length = 0.0;        // 0: long enough for the spread; else checked against it
  // Heap
  int heap_particles = 4000;
  double heap_length = 0.0;        // along x; 0: from the particle count (square-ish heap)
  std::vector<SizeClass> psd = paper_psd();
  // Timeline [s], [m s-1]
  double settle_time = 0.02;       // the heap settles this long before the lift (a fixed time: a large
                                   // heap is still compacting then, see docs/solver.md)
  double lift_time = 0.005;
  double accel_time = 0.02;
  double blade_speed = 0.08;
  // Materials (paper Table 1; blade 316L)
  double blade_youngs_modulus = 193e9, blade_poisson_ratio = 0.3, blade_density = 7980.0;
  double friction = 0.65, blade_friction = 0.44, restitution = 0.7, rolling_friction = 0.8,
         rolling_damping = 0.3, surface_energy = 8.0e-3;
  // Output intervals [s]
  double frame_interval = 5e-3;           // particle snapshots
  double contact_interval = 0.5e-3;       // contacts near the blade edge
  double contact_region = 1.5e-3;         // half-size of that region around the blade's bottom edge [m]
  double full_contact_interval = 20e-3;   // all contacts
  double signal_interval = 1e-4;          // wall forces and blade position
  // Jam-triggered capture (capture_settings.hpp): dense contact frames near the blade edge
  // while the base force is above its running baseline; off while capture_interval is 0.
  double capture_interval = 0.0, capture_sigmas = 5.0, capture_off_sigmas = 2.0, capture_pre = 0.5e-3,
         capture_post = 0.5e-3, capture_baseline_span = 0.1;
  std::uint64_t seed = 1;
  // Solver: the time step as a fraction of the smallest particle's Rayleigh time, and the
  // Verlet skin [m] (0: automatic, half the smallest radius); scene.hpp RunSpec.
  double time_step_fraction = 0.2;
  double skin = 0.0;
  // The model choices (scene.hpp ContactModelSpec): the adhesion convention, the
  // friction and rolling caps, the rolling stiffness factor.
  ContactModelSpec contact;
};

// The capture settings of a case.
CaptureSettings capture_settings(const SpreadingCase& c);

// The preset's values ("smoke", "quick", "paper"); throws ConfigError for another name.
SpreadingCase spreading_preset(const std::string& name);

// Derived timeline and layout, in the dump's terms (docs/dump-schema.md /parameters).
struct SpreadingLayout {
  double lift_start_time, motion_start_time, constant_speed_time, end_time;  // [s]
  double blade_start_x;            // front face when the motion starts [m]
  double layer_x_min, layer_x_max;  // base region the layer is judged on [m]
  double domain_x_max;             // end of the base: particles beyond it fall off [m]
  double heap_length, heap_x_min;  // [m]
};
SpreadingLayout spreading_layout(const SpreadingCase& c);

// Checks the inputs (clear ConfigError before any work) and returns warnings
// (e.g. a gap below the largest diameter: valid physics, large particles cannot pass).
std::vector<std::string> check_spreading_case(const SpreadingCase& c);

// The paper's base, named "base", its top at z = 0: fixed caps (rough) or a plane (smooth).
WallSpec paper_base(BaseType base, double cap_radius, double cap_spacing);

// The paper's sand ("sand", density 2650 unless given, E = 50 MPa, nu = 0.3) and a steel
// ("steel"), the sand-sand contact as the default interaction and sand-steel with its
// own friction; the model choices of `contact`.
struct SandAndSteel {
  double sand_density = 2650.0;
  double steel_density, steel_youngs_modulus, steel_poisson_ratio;
  double friction, steel_friction, restitution, rolling_friction, rolling_damping, surface_energy;
};
void add_sand_and_steel(Scene& s, const SandAndSteel& m, const ContactModelSpec& contact);

// The model choices as the lines of a case record ("adhesion_convention = ..." ...).
std::string contact_model_lines(const ContactModelSpec& c);

// The full scene: materials, walls (base, blade with its timeline), heap
// particles deposited without overlap in front of the blade.
Scene build_spreading_scene(const SpreadingCase& c);

// Walls the deposition must respect, for a container other than the open box:
// `accepts` says whether a sphere of radius r may fall at (x, y) (else another
// point is drawn), `lowest_z` is the lowest centre height its walls allow there.
struct DepositionContainer {
  std::function<bool(double x, double y, double r)> accepts;
  std::function<double(double x, double y, double r)> lowest_z;
};

// Heap by random sequential deposition: each sphere falls at a random (x, y) in
// [x0, x1] x [0, width) until it rests on the base (z = r above base_top) or on
// an earlier sphere. Fast, overlap-free, then settled by the solver.
std::vector<ParticleSpec> deposit_heap(const std::vector<double>& diameters, double x0, double x1, double width,
                                       double base_top, std::uint64_t seed, const std::string& material,
                                       const DepositionContainer* container = nullptr);

}  // namespace jam
