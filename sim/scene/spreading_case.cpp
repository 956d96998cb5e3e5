#include "sim/scene/spreading_case.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <unordered_map>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam {

namespace {

// Free space kept behind the blade's rear face at the start [m].
constexpr double kRearMargin = 0.3e-3;
// Space beyond the spread so the heap front is still on the base when the blade stops [m].
constexpr double kEndMargin = 1.5e-3;
// Solid fraction assumed to size a heap from its particle count.
constexpr double kHeapPacking = 0.55;

using schema::general;

std::string where(const SpreadingCase& c) { return "case '" + c.preset + "'"; }

double max_diameter(const std::vector<SizeClass>& psd) {
  double d = 0.0;
  for (const auto& k : psd)
    if (k.fraction > 0.0) d = std::max(d, k.diameter);
  return d;
}

double mean_volume(const std::vector<SizeClass>& psd) {
  double v = 0.0, f = 0.0;
  for (const auto& k : psd) {
    v += k.fraction * std::numbers::pi / 6.0 * k.diameter * k.diameter * k.diameter;
    f += k.fraction;
  }
  return f > 0.0 ? v / f : 0.0;
}

}  // namespace

CaptureSettings capture_settings(const SpreadingCase& c) {
  return {c.capture_interval, c.capture_sigmas, c.capture_off_sigmas, c.capture_pre, c.capture_post, c.capture_baseline_span};
}

SpreadingCase spreading_preset(const std::string& name) {
  SpreadingCase c;
  c.preset = name;
  if (name == "smoke") {
    // A few hundred particles: seconds, for tests and quick looks.
    c.width = 1.2e-3;
    c.heap_particles = 300;
    c.spread_length = 2e-3;
    c.settle_time = 0.005;
    c.frame_interval = 2.5e-3;
    c.full_contact_interval = 10e-3;
  } else if (name == "quick") {
    // The same physics at a smaller size: minutes on 2 cores.
    c.width = 3e-3;
    c.heap_particles = 4000;
    c.spread_length = 8e-3;
    c.settle_time = 0.02;
  } else if (name == "paper") {
    // The paper's case: 3 mm wide, 40 mm of spreading (0.5 s at 80 mm/s).
    c.width = 3e-3;
    c.heap_particles = 30000;
    c.spread_length = 40e-3;
    c.settle_time = 0.05;
    c.frame_interval = 10e-3;
  } else {
    throw ConfigError("command line", "preset", "expected one of smoke, quick, paper, got '" + name + "'");
  }
  return c;
}

SpreadingLayout spreading_layout(const SpreadingCase& c) {
  SpreadingLayout l;
  l.lift_start_time = c.settle_time;
  l.motion_start_time = l.lift_start_time + c.lift_time;
  l.constant_speed_time = l.motion_start_time + c.accel_time;
  l.end_time = l.constant_speed_time + c.spread_length / c.blade_speed;
  l.blade_start_x = kRearMargin + c.blade_thickness;
  const double accel_distance = 0.5 * c.blade_speed * c.accel_time;
  const double travel = accel_distance + c.spread_length;
  // The layer is the base swept by the blade's rear face at constant speed.
  l.layer_x_min = l.blade_start_x - c.blade_thickness + accel_distance;
  l.layer_x_max = l.blade_start_x - c.blade_thickness + travel;
  l.heap_x_min = l.blade_start_x;
  l.heap_length = c.heap_length > 0.0
                      ? c.heap_length
                      : std::sqrt(c.heap_particles * mean_volume(c.psd) / (kHeapPacking * c.width));
  l.heap_length = std::max(l.heap_length, 2.0 * max_diameter(c.psd));
  l.domain_x_max = c.base_length > 0.0
                       ? c.base_length
                       : std::max(l.blade_start_x + travel, l.heap_x_min + l.heap_length) + kEndMargin;
  return l;
}

std::vector<std::string> check_spreading_case(const SpreadingCase& c) {
  const std::string f = where(c);
  const auto positive = [&](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(f, key, "expected a finite value > 0, got " + general(v));
  };
  positive("gap_height", c.gap_height);
  positive("width", c.width);
  positive("blade_thickness", c.blade_thickness);
  positive("spread_length", c.spread_length);
  positive("blade_speed", c.blade_speed);
  positive("lift_time", c.lift_time);
  positive("accel_time", c.accel_time);
  positive("frame_interval", c.frame_interval);
  positive("contact_interval", c.contact_interval);
  positive("signal_interval", c.signal_interval);
  positive("time_step_fraction", c.time_step_fraction);
  if (c.time_step_fraction > kMaxTimeStepFraction)
    throw ConfigError(f, "time_step_fraction",
                      "expected at most " + general(kMaxTimeStepFraction) + " (of the Rayleigh time), got " +
                          general(c.time_step_fraction));
  if (!(c.skin >= 0.0) || !std::isfinite(c.skin))
    throw ConfigError(f, "skin", "expected a finite value >= 0 (0: automatic), got " + general(c.skin));
  if (const auto problems = check_capture_settings(capture_settings(c)); !problems.empty()) {
    const std::string& first = problems.front();
    const std::size_t colon = first.find(": ");
    throw ConfigError(f, first.substr(0, colon), first.substr(colon + 2));
  }
  positive("rolling_stiffness_factor", c.contact.rolling_stiffness_factor);
  if (c.settle_time < 0.0) throw ConfigError(f, "settle_time", "expected >= 0, got " + general(c.settle_time));
  if (c.heap_particles < 1)
    throw ConfigError(f, "heap_particles", "expected at least 1, got " + std::to_string(c.heap_particles));
  if (c.psd.empty()) throw ConfigError(f, "psd", "expected at least one size class");
  for (const auto& k : c.psd)
    if (!(k.diameter > 0.0) || k.fraction < 0.0)
      throw ConfigError(f, "psd", "expected diameters > 0 and fractions >= 0");
  const SpreadingLayout l = spreading_layout(c);
  if (c.base_length > 0.0 && l.layer_x_max + c.blade_thickness > c.base_length)
    throw ConfigError(f, "spread_length",
                      "the blade would travel to x = " + general(l.layer_x_max + c.blade_thickness) +
                          " m, beyond the base (base_length = " + general(c.base_length) + " m)");
  if (c.base == BaseType::rough && !(c.cap_spacing > 0.0 && c.cap_spacing < std::sqrt(2.0) * c.cap_radius))
    throw ConfigError(f, "cap_spacing", "expected a value in (0, sqrt(2)*cap_radius)");
  std::vector<std::string> warnings;
  const double d_max = max_diameter(c.psd);
  if (c.gap_height < d_max)
    warnings.push_back("gap height " + general(c.gap_height * 1e6) + " um is below the largest particle diameter " +
                       general(d_max * 1e6) + " um: the largest particles cannot pass the gap");
  return warnings;
}

std::vector<ParticleSpec> deposit_heap(const std::vector<double>& diameters, double x0, double x1, double width,
                                       double base_top, std::uint64_t seed, const std::string& material,
                                       const DepositionContainer* container) {
  double d_max = 0.0;
  for (double d : diameters) d_max = std::max(d_max, d);
  // Columns of one largest diameter: a falling sphere can only touch spheres in
  // its own and the 8 neighbouring columns.
  const int nx = std::max(1, static_cast<int>(std::floor((x1 - x0) / d_max)));
  const int ny = std::max(1, static_cast<int>(std::floor(width / d_max)));
  const double cx = (x1 - x0) / nx, cy = width / ny;
  std::vector<std::vector<std::size_t>> column(static_cast<std::size_t>(nx) * ny);
  std::vector<ParticleSpec> out;
  out.reserve(diameters.size());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double kGap = 1e-7;  // a hair of clearance: no initial overlaps
  for (double d : diameters) {
    const double r = 0.5 * d;
    double x = 0.0, y = 0.0;
    for (int tries = 0;; ++tries) {
      x = x0 + r + u(rng) * std::max(0.0, x1 - x0 - d);
      y = u(rng) * width;
      if (!container || container->accepts(x, y, r)) break;
      if (tries > 100000)
        throw ConfigError("deposition", "container", "no place found for a sphere of diameter " + general(d) + " m");
    }
    const int ix = std::clamp(static_cast<int>((x - x0) / cx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(y / cy), 0, ny - 1);
    double z = base_top + r;
    if (container) z = std::max(z, container->lowest_z(x, y, r));
    for (int dx = -1; dx <= 1; ++dx) {
      const int gx = ix + dx;
      if (gx < 0 || gx >= nx) continue;
      // Each periodic column once, also when there are fewer than three across.
      const int ylo = ny < 3 ? 0 : iy - 1, yhi = ny < 3 ? ny - 1 : iy + 1;
      for (int yy = ylo; yy <= yhi; ++yy) {
        const int gy = (yy + ny) % ny;
        for (std::size_t k : column[static_cast<std::size_t>(gx) * ny + gy]) {
          const ParticleSpec& q = out[k];
          double ddy = y - q.position.y();
          ddy -= width * std::round(ddy / width);
          const double ddx = x - q.position.x();
          const double reach = r + q.radius;
          const double rho2 = ddx * ddx + ddy * ddy;
          if (rho2 < reach * reach) z = std::max(z, q.position.z() + std::sqrt(reach * reach - rho2));
        }
      }
    }
    ParticleSpec p;
    p.id = static_cast<std::int64_t>(out.size());
    p.position = Vec3(x, y, z + kGap);
    p.radius = r;
    p.material = material;
    column[static_cast<std::size_t>(ix) * ny + iy].push_back(out.size());
    out.push_back(p);
  }
  return out;
}

WallSpec paper_base(BaseType type, double cap_radius, double cap_spacing) {
  WallSpec base;
  base.name = "base";
  base.material = "sand";
  if (type == BaseType::rough) {
    base.kind = WallKind::rough_plane;
    base.top_z = 0.0;
    base.cap_radius = cap_radius;
    base.cap_spacing = cap_spacing;
  } else {
    base.kind = WallKind::plane;
    base.point = Vec3::Zero();
    base.normal = Vec3(0, 0, 1);
  }
  return base;
}

void add_sand_and_steel(Scene& s, const SandAndSteel& m, const ContactModelSpec& contact) {
  s.materials.push_back({"sand", m.sand_density, 50e6, 0.3});
  s.materials.push_back({"steel", m.steel_density, m.steel_youngs_modulus, m.steel_poisson_ratio});
  s.default_interaction =
      InteractionSpec{"", "", m.friction, m.restitution, m.rolling_friction, m.rolling_damping, m.surface_energy};
  s.contact = contact;
  InteractionSpec steel = s.default_interaction;
  steel.material_a = "sand";
  steel.material_b = "steel";
  steel.friction = m.steel_friction;
  s.interactions.push_back(steel);
}

std::string contact_model_lines(const ContactModelSpec& c) {
  std::ostringstream t;
  t << "adhesion_convention = \"" << adhesion_convention_name(c.adhesion_convention) << "\"\nfriction_limit = \""
    << friction_limit_name(c.friction_limit) << "\"\nrolling_limit = \"" << rolling_limit_name(c.rolling_limit)
    << "\"\nrolling_stiffness_factor = " << c.rolling_stiffness_factor << "\n";
  return t.str();
}

Scene build_spreading_scene(const SpreadingCase& c) {
  check_spreading_case(c);
  const SpreadingLayout l = spreading_layout(c);
  Scene s;
  s.source_file = where(c);
  s.run.seed = c.seed;
  s.run.time_step_fraction = c.time_step_fraction;
  s.run.skin = c.skin;
  s.run.duration = l.end_time;
  s.run.output_interval = c.frame_interval;
  add_sand_and_steel(s,
                     {2650.0, c.blade_density, c.blade_youngs_modulus, c.blade_poisson_ratio, c.friction,
                      c.blade_friction, c.restitution, c.rolling_friction, c.rolling_damping, c.surface_energy},
                     c.contact);
  s.walls.push_back(paper_base(c.base, c.cap_radius, c.cap_spacing));

  const auto diameters = sample_diameters(c.psd, c.heap_particles, c.seed);
  s.particles = deposit_heap(diameters, l.heap_x_min + 1e-6, l.heap_x_min + l.heap_length, c.width, 0.0,
                             c.seed + 1, "sand");
  double top = 0.0;
  for (const auto& p : s.particles) top = std::max(top, p.position.z() + p.radius);
  s.domain.lower = Vec3(0.0, 0.0, -0.5e-3);
  s.domain.upper = Vec3(l.domain_x_max, c.width, top + 2e-3);

  // The blade starts on the base (its bottom at the base top), lifts to the gap,
  // accelerates at a constant rate to U, then moves at U.
  WallSpec b;
  b.kind = WallKind::block;
  b.name = "blade";
  b.material = "steel";
  b.lower = Vec3(l.blade_start_x - c.blade_thickness, -c.width, 0.0);
  b.upper = Vec3(l.blade_start_x, 2.0 * c.width, s.domain.upper.z() + 1e-3);
  const Vec3 lift(0, 0, c.gap_height / c.lift_time), u(c.blade_speed, 0, 0);
  b.motion.segments.push_back({l.lift_start_time, l.motion_start_time, lift, lift});
  b.motion.segments.push_back({l.motion_start_time, l.constant_speed_time, Vec3::Zero(), u});
  b.motion.segments.push_back({l.constant_speed_time, std::numeric_limits<double>::infinity(), u, u});
  s.walls.push_back(b);
  s.capture = capture_settings(c);

  std::ostringstream text;
  text << "# spreading case (jamscope simulate), SI units\n"
       << "preset = \"" << c.preset << "\"\ngap_height = " << c.gap_height << "\nbase = \""
       << (c.base == BaseType::rough ? "rough" : "smooth") << "\"\ncap_radius = " << c.cap_radius
       << "\ncap_spacing = " << c.cap_spacing << "\nwidth = " << c.width
       << "\nblade_thickness = " << c.blade_thickness << "\nblade_speed = " << c.blade_speed
       << "\nspread_length = " << c.spread_length << "\nheap_particles = " << c.heap_particles
       << "\nheap_length = " << l.heap_length << "\nsettle_time = " << c.settle_time
       << "\nlift_time = " << c.lift_time << "\naccel_time = " << c.accel_time << "\nseed = " << c.seed
       << "\nsurface_energy = " << c.surface_energy << "\nrolling_friction = " << c.rolling_friction << "\n"
       << contact_model_lines(c.contact);
  // Only when set: the text (and fingerprint) of runs at the defaults stays as it was.
  if (c.time_step_fraction != SpreadingCase{}.time_step_fraction)
    text << "time_step_fraction = " << schema::number_text(c.time_step_fraction) << "\n";
  if (c.skin != 0.0) text << "skin = " << schema::number_text(c.skin) << "\n";
  if (c.capture_interval > 0.0)  // only then: the text of runs without capture stays as it was
    text << "capture_interval = " << c.capture_interval << "\ncapture_sigmas = " << c.capture_sigmas
         << "\ncapture_off_sigmas = " << c.capture_off_sigmas << "\ncapture_pre = " << c.capture_pre
         << "\ncapture_post = " << c.capture_post << "\ncapture_baseline_span = " << c.capture_baseline_span << "\n";
  s.source_text = text.str();
  return s;
}

}  // namespace jam
