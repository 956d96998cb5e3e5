#pragma once
// One contact snapshot as plain data, independent of HDF5: what the /contacts
// group of the dump (docs/dump-schema.md) holds for one frame, plus the
// particle table of the same moment. The network analyses (jammed clusters,
// stress chains) take this and nothing else, so they run the same on frames
// read from a dump, converted from another code, or built by a test.
//
// Conventions (those of the dump):
// - pair ids are particle ids, not slots; id_b < 0 is a wall: -1 = base,
//   -2 = blade, -3, -4 ... other walls.
// - normal_force and tangential_force act on particle id_a; particle id_b
//   (if it is a particle) feels the opposite force.
// - SI units; x spreading direction, y periodic, z up.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace jam::network {

using Vec3 = std::array<double, 3>;

inline constexpr std::int64_t base_wall_id = -1;
inline constexpr std::int64_t blade_wall_id = -2;

struct Contact {
  std::int64_t id_a = 0;
  std::int64_t id_b = 0;    // < 0: a wall
  Vec3 normal_force{};      // [N] on id_a
  Vec3 tangential_force{};  // [N] on id_a
  Vec3 point{};             // [m] contact point
  double overlap = 0.0;     // [m] negative while a JKR neck is stretched

  bool with_wall() const { return id_b < 0; }
};

struct Particle {
  std::int64_t id = 0;
  Vec3 position{};      // [m] centre
  double radius = 0.0;  // [m]
};

struct ContactFrame {
  double time = 0.0;  // [s]
  std::vector<Contact> contacts;
  std::vector<Particle> particles;  // any order, ids unique
  // [m] box length along each periodic axis, 0 where the axis is not
  // periodic (the dump: y periodic with the box edge, x and z not). Branch
  // vectors and distances use the minimum image along periodic axes, so a
  // contact that straddles the seam has a short branch vector.
  Vec3 period{0.0, 0.0, 0.0};
};

inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Normal + tangential force on id_a [N].
inline Vec3 total_force(const Contact& c) { return add(c.normal_force, c.tangential_force); }
inline double force_magnitude(const Contact& c) { return norm(total_force(c)); }

// d wrapped to its minimum image along the frame's periodic axes.
inline Vec3 minimum_image(const ContactFrame& frame, Vec3 d) {
  for (std::size_t k = 0; k < 3; ++k) {
    const double L = frame.period[k];
    if (L > 0.0) d[k] -= L * std::round(d[k] / L);
  }
  return d;
}

// Id -> particle of one frame's table, built once (O(N)) so the analyses
// look particles up in O(1) per contact. Holds a pointer into `particles`:
// the vector must outlive the lookup and stay unchanged.
class ParticleLookup {
 public:
  explicit ParticleLookup(const std::vector<Particle>& particles) : particles_(&particles) {
    index_.reserve(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i) {
      if (!index_.emplace(particles[i].id, i).second) {
        throw std::invalid_argument("contact frame: particle id " +
                                    std::to_string(particles[i].id) + " appears twice");
      }
    }
  }

  // nullptr when the id is not in the table.
  const Particle* find(std::int64_t id) const {
    const auto it = index_.find(id);
    return it == index_.end() ? nullptr : &(*particles_)[it->second];
  }

  // Throws std::out_of_range naming the id when it is not in the table.
  const Particle& at(std::int64_t id) const {
    const Particle* p = find(id);
    if (p == nullptr) {
      throw std::out_of_range("contact frame: particle id " + std::to_string(id) +
                              " is not in the frame's particle table");
    }
    return *p;
  }

  // Position of the particle in the frame's table (for per-particle arrays).
  std::size_t slot(std::int64_t id) const {
    return static_cast<std::size_t>(&at(id) - particles_->data());
  }

  std::size_t size() const { return particles_->size(); }

 private:
  const std::vector<Particle>* particles_;
  std::unordered_map<std::int64_t, std::size_t> index_;
};

}  // namespace jam::network
