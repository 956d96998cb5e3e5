// Format-independent checks of a Scene; see scene_validate.hpp. Every check
// reports the first problem only: one clear message beats a list in which the
// later entries are consequences of the first.
#include "sim/scene/scene_validate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"

namespace jam {

namespace {

using schema::general;

// Streamed rather than concatenated: GCC 12 gives a false -Wrestrict on
// `"[" + std::string` chains at -O2.
std::string vec(const Vec3& v) {
  std::ostringstream out;
  out << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return out.str();
}

std::string at(std::string_view array, std::size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

// Range checks that all throw ConfigError(file, key, "expected ..., got ...").
// The comparisons are written so that NaN fails every one of them.
class Checker {
 public:
  explicit Checker(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw ConfigError(file_, key, problem);
  }

  void finite(const std::string& key, double v) const {
    if (!std::isfinite(v)) fail(key, "expected a finite number, got " + general(v));
  }
  void finite(const std::string& key, const Vec3& v) const {
    if (!v.allFinite()) fail(key, "expected finite components, got " + vec(v));
  }
  void positive(const std::string& key, double v) const {
    if (!(v > 0.0 && std::isfinite(v))) fail(key, "expected > 0, got " + general(v));
  }
  void non_negative(const std::string& key, double v) const {
    if (!(v >= 0.0 && std::isfinite(v))) fail(key, "expected >= 0, got " + general(v));
  }
  // lo < v < hi
  void open_interval(const std::string& key, double v, double lo, double hi) const {
    if (!(v > lo && v < hi)) fail(key, "expected a value in (" + general(lo) + ", " + general(hi) + "), got " + general(v));
  }
  // lo < v <= hi
  void left_open_interval(const std::string& key, double v, double lo, double hi) const {
    if (!(v > lo && v <= hi)) fail(key, "expected a value in (" + general(lo) + ", " + general(hi) + "], got " + general(v));
  }

 private:
  const std::string& file_;
};

void check_run(const RunSpec& r, const Checker& c) {
  c.non_negative("run.time_step", r.time_step);
  c.positive("run.time_step_fraction", r.time_step_fraction);
  c.positive("run.duration", r.duration);
  c.non_negative("run.output_interval", r.output_interval);
  c.finite("run.gravity", r.gravity);
  if (r.threads < 0) c.fail("run.threads", "expected >= 0 (0: OpenMP default), got " + std::to_string(r.threads));
  c.non_negative("run.skin", r.skin);
}

void check_domain(const DomainSpec& d, const Checker& c) {
  c.finite("domain.lower", d.lower);
  c.finite("domain.upper", d.upper);
  if (!(d.lower.array() < d.upper.array()).all())
    c.fail("domain.upper", "expected every component > domain.lower " + vec(d.lower) + ", got " + vec(d.upper));
}

void check_contact(const ContactModelSpec& m, const Checker& c) {
  c.positive("contact.rolling_stiffness_factor", m.rolling_stiffness_factor);
}

// Returns name -> index, the lookup the later reference checks use.
std::unordered_map<std::string, std::size_t> check_materials(const std::vector<MaterialSpec>& materials,
                                                             const Checker& c) {
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const MaterialSpec& m = materials[i];
    const std::string key = at("materials", i);
    if (m.name.empty()) c.fail(key + ".name", "expected a non-empty material name");
    const auto [it, inserted] = index.emplace(m.name, i);
    if (!inserted)
      c.fail(key + ".name", "duplicate material name \"" + m.name + "\" (also " + at("materials", it->second) + ")");
    c.positive(key + ".density", m.density);
    c.positive(key + ".youngs_modulus", m.youngs_modulus);
    // The bounds of a stable isotropic solid: bulk and shear moduli positive.
    c.open_interval(key + ".poisson_ratio", m.poisson_ratio, -1.0, 0.5);
  }
  return index;
}

class MaterialNames {
 public:
  MaterialNames(const std::vector<MaterialSpec>& materials, const Checker& c)
      : materials_(materials), index_(check_materials(materials, c)), c_(c) {}

  void require(const std::string& key, const std::string& name) const {
    if (index_.count(name)) return;
    std::string known;
    for (const auto& m : materials_) known += (known.empty() ? "" : ", ") + m.name;
    c_.fail(key, "unknown material \"" + name + "\"; expected one of the [[materials]] names" +
                     (known.empty() ? " (none given)" : ": " + known));
  }

 private:
  const std::vector<MaterialSpec>& materials_;
  std::unordered_map<std::string, std::size_t> index_;
  const Checker& c_;
};

void check_interaction_values(const std::string& key, const InteractionSpec& s, const Checker& c) {
  c.non_negative(key + ".friction", s.friction);
  c.left_open_interval(key + ".restitution", s.restitution, 0.0, 1.0);
  c.non_negative(key + ".rolling_friction", s.rolling_friction);
  c.non_negative(key + ".rolling_damping", s.rolling_damping);
  c.non_negative(key + ".surface_energy", s.surface_energy);
}

void check_interactions(const Scene& s, const MaterialNames& names, const Checker& c) {
  check_interaction_values("interaction", s.default_interaction, c);
  // A pair is unordered: (sand, steel) and (steel, sand) are the same contact.
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < s.interactions.size(); ++i) {
    const InteractionSpec& p = s.interactions[i];
    const std::string key = at("interactions", i);
    names.require(key + ".materials", p.material_a);
    names.require(key + ".materials", p.material_b);
    const auto& [lo, hi] = std::minmax(p.material_a, p.material_b);
    const auto [it, inserted] = seen.emplace(lo + '\n' + hi, i);
    if (!inserted)
      c.fail(key + ".materials",
             "the pair (" + lo + ", " + hi + ") is already given by " + at("interactions", it->second));
    check_interaction_values(key, p, c);
  }
}

void check_motion(const std::string& key, const KinematicPath& path, const Checker& c) {
  for (std::size_t i = 0; i < path.segments.size(); ++i) {
    const PathSegment& seg = path.segments[i];
    const std::string k = key + "." + at("motion", i);
    c.finite(k + ".t_begin", seg.t_begin);
    // t_end = +inf is an open-ended segment.
    if (!(seg.t_end > seg.t_begin))
      c.fail(k + ".t_end", "expected > t_begin (" + general(seg.t_begin) + "), got " + general(seg.t_end));
    c.finite(k + ".velocity", seg.v_begin);
    c.finite(k + ".velocity_end", seg.v_end);
    if (i == 0) continue;
    const double previous_end = path.segments[i - 1].t_end;
    const std::string previous = at("motion", i - 1);
    if (std::isinf(previous_end))
      c.fail(k + ".t_begin", previous + " has no t_end and lasts forever, so no segment may follow it");
    if (!(seg.t_begin >= previous_end))
      c.fail(k + ".t_begin", "expected >= " + general(previous_end) + ", the end of " + previous +
                                 ": segments must be in time order and must not overlap; got " + general(seg.t_begin));
  }
}

void check_wall_geometry(const std::string& key, const WallSpec& wall, const Checker& c) {
  switch (wall.kind) {
    case WallKind::plane:
      c.finite(key + ".point", wall.point);
      c.finite(key + ".normal", wall.normal);
      if (!(wall.normal.norm() > 0.0)) c.fail(key + ".normal", "expected a non-zero vector, got " + vec(wall.normal));
      break;
    case WallKind::block:
      c.finite(key + ".lower", wall.lower);
      c.finite(key + ".upper", wall.upper);
      if (!(wall.lower.array() < wall.upper.array()).all())
        c.fail(key + ".upper", "expected every component > lower " + vec(wall.lower) + ", got " + vec(wall.upper));
      check_motion(key, wall.motion, c);
      break;
    case WallKind::rough_plane:
      c.finite(key + ".top_z", wall.top_z);
      c.positive(key + ".cap_radius", wall.cap_radius);
      // Caps that do not overlap would leave holes a particle could fall into.
      // Below sqrt(2) R the caps overlap along the lattice diagonal too, so the surface has no holes.
      if (!(wall.cap_spacing > 0.0 && wall.cap_spacing < std::sqrt(2.0) * wall.cap_radius))
        c.fail(key + ".cap_spacing", "expected a value in (0, sqrt(2)*cap_radius) = (0, " +
                                         general(std::sqrt(2.0) * wall.cap_radius) + "), got " + general(wall.cap_spacing));
      c.non_negative(key + ".cap_jitter", wall.cap_jitter);
      break;
    case WallKind::cone:
      c.finite(key + ".point", wall.point);
      c.non_negative(key + ".lower_radius", wall.lower_radius);
      c.non_negative(key + ".upper_radius", wall.upper_radius);
      c.non_negative(key + ".height", wall.height);
      if (!(wall.height > 0.0 || wall.lower_radius != wall.upper_radius))
        c.fail(key + ".height", "expected > 0 (or two different radii, a flat ring); got a cone of no extent");
      check_motion(key, wall.motion, c);
      break;
  }
}

// The cone's contact is computed without the periodic image in y, so a particle
// must never be able to touch it across the y boundary.
void check_cones_clear_of_period(const Scene& s, const Checker& c) {
  double d_max = 0.0;
  for (const auto& p : s.particles) d_max = std::max(d_max, 2.0 * p.radius);
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const WallSpec& wall = s.walls[i];
    if (wall.kind != WallKind::cone) continue;
    const double reach = std::max(wall.lower_radius, wall.upper_radius) + d_max;
    if (!(wall.point.y() - reach >= s.domain.lower.y() && wall.point.y() + reach <= s.domain.upper.y()))
      c.fail(at("walls", i) + ".point",
             "expected the cone and one largest particle diameter around it (y in [" + general(wall.point.y() - reach) +
                 ", " + general(wall.point.y() + reach) + "]) within the periodic y range [" + general(s.domain.lower.y()) +
                 ", " + general(s.domain.upper.y()) + "]");
  }
}

void check_walls(const std::vector<WallSpec>& walls, const MaterialNames& names, const Checker& c) {
  std::unordered_map<std::string, std::size_t> seen;  // named walls must be unique: dumps refer to them by name
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const WallSpec& wall = walls[i];
    const std::string key = at("walls", i);
    if (!wall.name.empty()) {
      const auto [it, inserted] = seen.emplace(wall.name, i);
      if (!inserted)
        c.fail(key + ".name", "duplicate wall name \"" + wall.name + "\" (also " + at("walls", it->second) + ")");
    }
    names.require(key + ".material", wall.material);
    check_wall_geometry(key, wall, c);
  }
}

// x and z are closed intervals (a centre exactly on a bounding wall is fine);
// y is one period [lower, upper), so every position has a single image.
void check_inside(const std::string& key, const Vec3& p, const DomainSpec& d, const Checker& c) {
  const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const bool periodic = a == 1;
    const bool inside = p[a] >= d.lower[a] && (periodic ? p[a] < d.upper[a] : p[a] <= d.upper[a]);
    if (inside) continue;
    const std::string range = "[" + general(d.lower[a]) + ", " + general(d.upper[a]) + (periodic ? ")" : "]");
    c.fail(key, std::string("outside the domain: ") + axis[a] + " = " + general(p[a]) + " is not in " + range +
                    (periodic ? " (y is periodic: give positions within one period)" : ""));
  }
}

void check_particle(std::size_t i, const ParticleSpec& p, const Scene& s, const MaterialNames& names,
                    const Checker& c) {
  const std::string key = at("particles", i);
  c.positive(key + ".radius", p.radius);
  const double width = s.domain.upper.y() - s.domain.lower.y();
  // A sphere wider than the period would touch its own periodic image.
  if (2.0 * p.radius >= width)
    c.fail(key + ".radius",
           "expected a diameter below the periodic y width " + general(width) + ", got radius " + general(p.radius));
  c.finite(key + ".position", p.position);
  c.finite(key + ".velocity", p.velocity);
  c.finite(key + ".angular_velocity", p.angular_velocity);
  if (p.id < -1) c.fail(key + ".id", "expected >= 0 (or -1: assigned in file order), got " + std::to_string(p.id));
  names.require(key + ".material", p.material);
  check_inside(key + ".position", p.position, s.domain, c);
}

void check_unique_ids(const std::vector<ParticleSpec>& particles, const Checker& c) {
  std::vector<std::pair<std::int64_t, std::size_t>> ids;  // (id, index) of explicit ids
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles[i].id >= 0) ids.emplace_back(particles[i].id, i);
  std::sort(ids.begin(), ids.end());
  for (std::size_t k = 1; k < ids.size(); ++k)
    if (ids[k].first == ids[k - 1].first)
      c.fail(at("particles", ids[k].second) + ".id",
             "duplicate id " + std::to_string(ids[k].first) + " (also " + at("particles", ids[k - 1].second) + ")");
}

// Overlap check on a cell grid whose cells are at least one largest diameter
// wide, so every overlapping pair lies in the same or adjacent cells. The
// particles are sorted by cell key with z fastest, so the three cells of a
// z-column are one contiguous run found by one binary search: O(N log N)
// without a hash table, well under a second for 1e5 particles.
class OverlapCheck {
 public:
  OverlapCheck(const Scene& s, const Checker& c) : s_(s), c_(c) {
    double r_max = 0.0;
    for (const auto& p : s.particles) r_max = std::max(r_max, p.radius);
    const Vec3 extent = s.domain.upper - s.domain.lower;
    for (int a = 0; a < 3; ++a) {
      // Capping the count keeps keys within 64 bits for any domain size.
      const double n = std::clamp(std::floor(extent[a] / (2.0 * r_max)), 1.0, kMaxCells);
      cells_[a] = static_cast<std::int64_t>(n);
      cell_width_[a] = extent[a] / n;
    }
    sort_by_cell();
  }

  void run() const {
    for (std::size_t i = 0; i < s_.particles.size(); ++i) check_neighbours(i);
  }

 private:
  static constexpr double kMaxCells = 1 << 20;
  static constexpr double kTolerance = 0.01;  // of the smaller radius
  using Cell = std::array<std::int64_t, 3>;

  Cell cell_of(std::size_t i) const {
    Cell cell;
    for (int a = 0; a < 3; ++a) {
      const double u = (s_.particles[i].position[a] - s_.domain.lower[a]) / cell_width_[a];
      cell[a] = std::clamp(static_cast<std::int64_t>(std::floor(u)), std::int64_t{0}, cells_[a] - 1);
    }
    return cell;
  }

  std::int64_t key_of(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (x * cells_[1] + y) * cells_[2] + z;
  }

  void sort_by_cell() {
    std::vector<std::pair<std::int64_t, std::size_t>> sorted;
    sorted.reserve(s_.particles.size());
    for (std::size_t i = 0; i < s_.particles.size(); ++i) {
      const Cell c = cell_of(i);
      sorted.emplace_back(key_of(c[0], c[1], c[2]), i);
    }
    std::sort(sorted.begin(), sorted.end());
    keys_.reserve(sorted.size());
    order_.reserve(sorted.size());
    for (const auto& [key, i] : sorted) {
      keys_.push_back(key);
      order_.push_back(i);
    }
  }

  // y wraps around. With fewer than 3 cells in y the wrapped rows repeat;
  // visiting one twice would report nothing new, so each is visited once.
  std::size_t neighbour_rows_y(std::int64_t y, std::array<std::int64_t, 3>& rows) const {
    std::size_t count = 0;
    for (std::int64_t d = -1; d <= 1; ++d) {
      const std::int64_t r = ((y + d) % cells_[1] + cells_[1]) % cells_[1];
      if (std::find(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(count), r) ==
          rows.begin() + static_cast<std::ptrdiff_t>(count))
        rows[count++] = r;
    }
    return count;
  }

  void check_neighbours(std::size_t i) const {
    const Cell home = cell_of(i);
    std::array<std::int64_t, 3> rows{};
    const std::size_t n_rows = neighbour_rows_y(home[1], rows);
    const std::int64_t z_lo = std::max<std::int64_t>(home[2] - 1, 0);
    const std::int64_t z_hi = std::min<std::int64_t>(home[2] + 1, cells_[2] - 1);
    for (std::int64_t x = home[0] - 1; x <= home[0] + 1; ++x) {
      if (x < 0 || x >= cells_[0]) continue;
      for (std::size_t r = 0; r < n_rows; ++r) {
        const std::int64_t last = key_of(x, rows[r], z_hi);
        auto k = std::lower_bound(keys_.begin(), keys_.end(), key_of(x, rows[r], z_lo));
        for (; k != keys_.end() && *k <= last; ++k) {
          const std::size_t j = order_[static_cast<std::size_t>(k - keys_.begin())];
          if (j > i) check_pair(i, j);
        }
      }
    }
  }

  void check_pair(std::size_t i, std::size_t j) const {
    const ParticleSpec& a = s_.particles[i];
    const ParticleSpec& b = s_.particles[j];
    Vec3 d = b.position - a.position;
    const double width = s_.domain.upper.y() - s_.domain.lower.y();
    d.y() -= width * std::round(d.y() / width);  // nearest periodic image
    const double overlap = a.radius + b.radius - d.norm();
    const double r_min = std::min(a.radius, b.radius);
    if (overlap <= kTolerance * r_min) return;
    c_.fail(at("particles", j) + ".position",
            "overlaps " + at("particles", i) + " by " + general(overlap) + " m (" + general(100.0 * overlap / r_min) +
                "% of the smaller radius); expected at most " + general(100.0 * kTolerance) + "%");
  }

  const Scene& s_;
  const Checker& c_;
  Cell cells_{};
  Vec3 cell_width_ = Vec3::Zero();
  std::vector<std::int64_t> keys_;  // cell key of each particle, ascending
  std::vector<std::size_t> order_;  // the particle index belonging to keys_[k]
};

void check_particles(const Scene& s, const MaterialNames& names, const Checker& c) {
  for (std::size_t i = 0; i < s.particles.size(); ++i) check_particle(i, s.particles[i], s, names, c);
  check_unique_ids(s.particles, c);
  if (s.particles.size() > 1) OverlapCheck(s, c).run();
}

}  // namespace

void validate_scene(const Scene& scene) {
  const Checker c(scene.source_file);
  check_run(scene.run, c);
  if (const auto problems = check_capture_settings(scene.capture); !problems.empty()) {
    // "capture_<key>: <problem>" names the spreading case's key; the file's is output.capture.<key>.
    const std::string& first = problems.front();
    const std::size_t prefix = std::string("capture_").size(), colon = first.find(": ");
    throw ConfigError(scene.source_file, "output.capture." + first.substr(prefix, colon - prefix), first.substr(colon + 2));
  }
  check_domain(scene.domain, c);  // before the particles, which are placed in it
  check_contact(scene.contact, c);
  const MaterialNames names(scene.materials, c);
  check_interactions(scene, names, c);
  check_walls(scene.walls, names, c);
  check_particles(scene, names, c);
  check_cones_clear_of_period(scene, c);
}

}  // namespace jam
