#include "sim/output/run_identity.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <vector>

namespace jam {

namespace {

// FNV-1a over a canonical text of everything the run is made of: a resume with other
// inputs would continue a different run into the same file.
struct Fingerprint {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void add(double v) { bytes(&v, sizeof v); }
  void add(std::int64_t v) { bytes(&v, sizeof v); }
  void add(std::uint64_t v) { bytes(&v, sizeof v); }
  void add(int v) { add(static_cast<std::int64_t>(v)); }
  void add(bool v) { add(static_cast<std::int64_t>(v)); }
  void add(const std::string& s) {
    add(static_cast<std::uint64_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void add(const Vec3& v) {
    add(v.x());
    add(v.y());
    add(v.z());
  }
};

std::string hex(std::uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

std::string run_fingerprint(const Scene& s, const std::optional<SpreadingCase>& c, const std::string& finished_rule) {
  Fingerprint f;
  f.add(s.domain.lower);
  f.add(s.domain.upper);
  f.add(s.run.time_step);
  f.add(s.run.time_step_fraction);
  f.add(s.run.force_time_step);
  f.add(s.run.duration);
  f.add(s.run.output_interval);
  f.add(s.run.gravity);
  f.add(s.run.skin);
  f.add(s.run.seed);  // not threads: results do not depend on them
  f.add(static_cast<int>(s.contact.adhesion_convention));
  f.add(s.contact.rolling_stiffness_factor);
  f.add(static_cast<int>(s.contact.friction_limit));
  f.add(static_cast<int>(s.contact.rolling_limit));
  for (const auto& m : s.materials) {
    f.add(m.name);
    f.add(m.density);
    f.add(m.youngs_modulus);
    f.add(m.poisson_ratio);
  }
  const auto interaction = [&](const InteractionSpec& i) {
    f.add(i.material_a);
    f.add(i.material_b);
    f.add(i.friction);
    f.add(i.restitution);
    f.add(i.rolling_friction);
    f.add(i.rolling_damping);
    f.add(i.surface_energy);
  };
  interaction(s.default_interaction);
  for (const auto& i : s.interactions) interaction(i);
  for (const auto& wall : s.walls) {
    f.add(static_cast<int>(wall.kind));
    f.add(wall.name);
    f.add(wall.material);
    f.add(wall.point);
    f.add(wall.normal);
    f.add(wall.lower);
    f.add(wall.upper);
    for (const auto& seg : wall.motion.segments) {
      f.add(seg.t_begin);
      f.add(seg.t_end);
      f.add(seg.v_begin);
      f.add(seg.v_end);
    }
    f.add(wall.top_z);
    f.add(wall.cap_radius);
    f.add(wall.cap_spacing);
    f.add(wall.cap_jitter);
    f.add(wall.cap_seed);
    if (wall.kind == WallKind::cone) {  // only then: older runs keep their fingerprints
      f.add(wall.lower_radius);
      f.add(wall.upper_radius);
      f.add(wall.height);
    }
  }
  for (const auto& p : s.particles) {
    f.add(p.id);
    f.add(p.position);
    f.add(p.velocity);
    f.add(p.angular_velocity);
    f.add(p.radius);
    f.add(p.material);
  }
  if (c) {  // the outputs' schedule is the case's, not the scene's
    f.add(c->frame_interval);
    f.add(c->contact_interval);
    f.add(c->contact_region);
    f.add(c->full_contact_interval);
    f.add(c->signal_interval);
  }
  if (s.capture.enabled()) {  // only then: runs without capture keep their fingerprints
    f.add(s.capture.interval);
    f.add(s.capture.sigmas);
    f.add(s.capture.off_sigmas);
    f.add(s.capture.pre);
    f.add(s.capture.post);
    f.add(s.capture.baseline_span);
  }
  if (!finished_rule.empty()) f.add(finished_rule);  // only then: older runs keep their fingerprints
  return hex(f.h);
}

std::string state_digest(const World& world) {
  std::vector<std::size_t> order(world.p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return world.p.id[a] < world.p.id[b]; });
  Fingerprint f;
  for (std::size_t i : order) {
    f.add(world.p.id[i]);
    f.add(world.p.x[i]);
    f.add(world.p.v[i]);
    f.add(world.p.omega[i]);
  }
  return hex(f.h);
}

}  // namespace jam
