#include "sim/scene/funnel_case.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam {

namespace {

// Solid fraction assumed to size the heap and the funnel from the particle count.
constexpr double kPacking = 0.55;
// The trapdoor's thickness and how far it reaches past the outlet [m].
constexpr double kGateThickness = 0.5e-3;

using schema::general;

double deg(double a) { return a * std::numbers::pi / 180.0; }

double solid_volume(const std::vector<double>& diameters) {
  double v = 0.0;
  for (double d : diameters) v += std::numbers::pi / 6.0 * d * d * d;
  return v;
}

// Base radius of a cone of this bulk volume at this angle.
double cone_radius(double bulk_volume, double angle) {
  return std::cbrt(3.0 * bulk_volume / (std::numbers::pi * std::tan(angle)));
}

std::vector<double> diameters_of(const FunnelCase& c) { return sample_diameters(c.psd, c.particles, c.seed); }

}  // namespace

FunnelCase funnel_preset(const std::string& name) {
  FunnelCase c;
  c.preset = name;
  if (name == "funnel") {
    // The calibration run: 5,000 particles give a heap of base radius about 20 D50
    // at 42 degrees, so the fitted part of the slope (0.2 ... 0.8 H) spans about 16 D50.
  } else if (name == "funnel-lift") {
    // The same sand and funnel, standing on the base and lifted off it.
    c.method = FunnelMethod::lift;
  } else if (name == "funnel-smoke") {
    // A few hundred particles and a short fill: seconds, for tests of the machinery.
    c.particles = 400;
    c.fill_time = 0.01;
    c.max_time = 0.15;
  } else {
    throw ConfigError("command line", "preset", "expected funnel, funnel-lift or funnel-smoke, got '" + name + "'");
  }
  return c;
}

void check_funnel_case(const FunnelCase& c) {
  const std::string f = "case '" + c.preset + "'";
  const auto positive = [&](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ConfigError(f, key, "expected a finite value > 0, got " + general(v));
  };
  positive("outlet_diameter", c.outlet_diameter);
  positive("particle_density", c.particle_density);
  positive("gate_speed", c.gate_speed);
  positive("lift_speed", c.lift_speed);
  positive("max_time", c.max_time);
  positive("rest_speed", c.rest_speed);
  if (!(c.rest_quantile > 0.0 && c.rest_quantile <= 1.0))
    throw ConfigError(f, "rest_quantile", "expected a fraction in (0, 1], got " + general(c.rest_quantile));
  positive("frame_interval", c.frame_interval);
  positive("rolling_stiffness_factor", c.contact.rolling_stiffness_factor);
  if (!(c.wall_angle_deg > 0.0 && c.wall_angle_deg <= 90.0))
    throw ConfigError(f, "wall_angle_deg", "expected an angle in (0, 90] degrees (90: a cylinder), got " + general(c.wall_angle_deg));
  if (!(c.outlet_height >= 0.0 && std::isfinite(c.outlet_height)))
    throw ConfigError(f, "outlet_height", "expected >= 0 (0: from the heap's size), got " + general(c.outlet_height));
  if (!(c.fill_margin >= 1.0 && std::isfinite(c.fill_margin)))
    throw ConfigError(f, "fill_margin", "expected >= 1 (the funnel holds the fill), got " + general(c.fill_margin));
  if (!(c.fill_time >= 0.0) || !(c.fill_time < c.max_time))
    throw ConfigError(f, "fill_time", "expected a value in [0, max_time), got " + general(c.fill_time));
  if (c.particles < 1) throw ConfigError(f, "particles", "expected at least 1, got " + std::to_string(c.particles));
  if (c.psd.empty()) throw ConfigError(f, "psd", "expected at least one size class");
  if (c.base == BaseType::rough && !(c.cap_spacing > 0.0 && c.cap_spacing < std::sqrt(2.0) * c.cap_radius))
    throw ConfigError(f, "cap_spacing", "expected a value in (0, sqrt(2)*cap_radius)");
  const FunnelLayout l = funnel_layout(c);
  if (c.outlet_diameter < 2.0 * l.d_max)
    throw ConfigError(f, "outlet_diameter", "expected at least two largest diameters (" + general(2.0 * l.d_max) +
                                                " m), got " + general(c.outlet_diameter));
  if (l.outlet_height < l.d_max)
    throw ConfigError(f, "outlet_height", "expected at least one largest diameter above the base (" + general(l.d_max) +
                                              " m), got " + general(l.outlet_height));
}

FunnelLayout funnel_layout(const FunnelCase& c) {
  FunnelLayout l;
  const std::vector<double> d = diameters_of(c);
  l.d50 = number_percentile(d, 0.5);
  l.d_max = *std::max_element(d.begin(), d.end());
  const double bulk = solid_volume(d) / kPacking;
  // 35 degrees is a wide guess for the base; the outlet sits above the apex of
  // the steepest heap expected (50 degrees), so the funnel never dips into it.
  l.expected_radius = cone_radius(bulk, deg(35.0));
  const double steep = cone_radius(bulk, deg(50.0)) * std::tan(deg(50.0));
  l.outlet_height = c.outlet_height > 0.0 ? c.outlet_height : 1.2 * steep + l.d_max;
  // The funnel's height holds fill_margin times the bulk volume (a truncated cone).
  // The radius grows by k per unit height; a cylinder's not at all (tan 90 is not infinite in floating point).
  const double r0 = 0.5 * c.outlet_diameter, k = c.wall_angle_deg == 90.0 ? 0.0 : 1.0 / std::tan(deg(c.wall_angle_deg));
  const auto volume = [&](double h) {
    const double r1 = r0 + k * h;
    return std::numbers::pi * h / 3.0 * (r0 * r0 + r0 * r1 + r1 * r1);
  };
  double lo = 0.0, hi = 1.0;
  while (volume(hi) < c.fill_margin * bulk) hi *= 2.0;
  for (int i = 0; i < 100; ++i) (volume(0.5 * (lo + hi)) < c.fill_margin * bulk ? lo : hi) = 0.5 * (lo + hi);
  l.funnel_height = hi;
  l.upper_radius = r0 + k * hi;
  l.box_width = std::max(3.2 * l.expected_radius, 2.0 * l.upper_radius + 4.0 * l.d_max);
  l.centre_x = l.centre_y = 0.5 * l.box_width;
  l.gate_open_time = c.fill_time;
  l.release_end_time = c.method == FunnelMethod::lift ? c.fill_time + l.outlet_height / c.lift_speed : c.fill_time;
  return l;
}

const char* funnel_method_name(FunnelMethod m) { return m == FunnelMethod::gate ? "gate" : "lift"; }

std::optional<FunnelMethod> parse_funnel_method(const std::string& word) {
  if (word == "gate") return FunnelMethod::gate;
  if (word == "lift") return FunnelMethod::lift;
  return std::nullopt;
}

double funnel_rest_speed(const FunnelCase& c) { return c.rest_speed * std::sqrt(9.81 * funnel_layout(c).d50); }

Scene build_funnel_scene(const FunnelCase& c) {
  check_funnel_case(c);
  const FunnelLayout l = funnel_layout(c);
  Scene s;
  s.source_file = "case '" + c.preset + "'";
  s.run.seed = c.seed;
  s.run.duration = c.max_time;
  s.run.output_interval = c.frame_interval;
  add_sand_and_steel(s,
                     {c.particle_density, c.wall_density, c.wall_youngs_modulus, c.wall_poisson_ratio, c.friction,
                      c.wall_friction, c.restitution, c.rolling_friction, c.rolling_damping, c.surface_energy},
                     c.contact);
  s.walls.push_back(paper_base(c.base, c.cap_radius, c.cap_spacing));

  // A lifted funnel starts on the base's top and ends with its outlet at outlet_height.
  const bool lift = c.method == FunnelMethod::lift;
  const double z_out = lift ? 0.0 : l.outlet_height, r0 = 0.5 * c.outlet_diameter;
  const double beta = deg(c.wall_angle_deg);
  WallSpec funnel;
  funnel.kind = WallKind::cone;
  funnel.name = "funnel";
  funnel.material = "steel";
  funnel.point = Vec3(l.centre_x, l.centre_y, z_out);
  funnel.lower_radius = r0;
  funnel.upper_radius = l.upper_radius;
  funnel.height = l.funnel_height;
  if (lift) {
    const Vec3 up(0, 0, c.lift_speed);
    funnel.motion.segments.push_back({l.gate_open_time, l.release_end_time, up, up});
  }
  s.walls.push_back(funnel);

  // The trapdoor closes the outlet until gate_open_time, then drops away faster
  // than the sand can follow it (g t stays below gate_speed for 2 gate_speed / g).
  if (!lift) {
    WallSpec gate;
    gate.kind = WallKind::block;
    gate.name = "gate";
    gate.material = "steel";
    const double reach = r0 + 2.0 * l.d_max;
    gate.lower = Vec3(l.centre_x - reach, l.centre_y - reach, z_out - kGateThickness);
    gate.upper = Vec3(l.centre_x + reach, l.centre_y + reach, z_out);
    const Vec3 down(0, 0, -c.gate_speed);
    gate.motion.segments.push_back({l.gate_open_time, std::numeric_limits<double>::infinity(), down, down});
    s.walls.push_back(gate);
  }

  // The fill: random sequential deposition onto the trapdoor (or the base) inside the funnel. A
  // centre at radius rho clears the inner face by (rho_wall(z) - rho) sin(beta).
  const double sin_b = std::sin(beta), tan_b = std::tan(beta);
  DepositionContainer inside;
  inside.accepts = [&](double x, double y, double r) {
    return std::hypot(x - l.centre_x, y - l.centre_y) + r / sin_b <= l.upper_radius;
  };
  inside.lowest_z = [&](double x, double y, double r) {
    const double past = std::hypot(x - l.centre_x, y - l.centre_y) + r / sin_b - r0;  // beyond the outlet's reach
    return past <= 0.0 ? z_out : z_out + past * tan_b;
  };
  s.particles = deposit_heap(diameters_of(c), l.centre_x - l.upper_radius, l.centre_x + l.upper_radius, l.box_width,
                             z_out, c.seed + 1, "sand", &inside);
  double top = l.outlet_height + l.funnel_height;  // where the funnel's rim ends up, lifted or not
  for (const auto& p : s.particles) top = std::max(top, p.position.z() + p.radius);
  s.domain.lower = Vec3(0.0, 0.0, -0.5e-3);
  s.domain.upper = Vec3(l.box_width, l.box_width, top + 2e-3);

  std::ostringstream text;
  text << "# funnel test (jamscope repose --preset funnel), SI units\n"
       << "preset = \"" << c.preset << "\"\nmethod = \"" << funnel_method_name(c.method) << "\"\nlift_speed = "
       << c.lift_speed << "\nparticles = " << c.particles << "\noutlet_diameter = " << c.outlet_diameter
       << "\nwall_angle_deg = " << c.wall_angle_deg << "\noutlet_height = " << l.outlet_height
       << "\nfunnel_height = " << l.funnel_height << "\nupper_radius = " << l.upper_radius
       << "\nbox_width = " << l.box_width << "\nbase = \"" << (c.base == BaseType::rough ? "rough" : "smooth")
       << "\"\nfill_time = " << c.fill_time << "\ngate_speed = " << c.gate_speed << "\nmax_time = " << c.max_time
       << "\nrest_speed = " << c.rest_speed << "\nrest_quantile = " << c.rest_quantile << "\nfriction = " << c.friction << "\nwall_friction = " << c.wall_friction
       << "\nrolling_friction = " << c.rolling_friction << "\nsurface_energy = " << c.surface_energy
       << "\nseed = " << c.seed << "\n"
       << contact_model_lines(c.contact);
  s.source_text = text.str();
  return s;
}

}  // namespace jam
