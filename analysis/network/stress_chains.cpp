#include "analysis/network/stress_chains.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <stdexcept>
#include <string>

namespace jam::network {
namespace {

Eigen::Vector3d eig(const Vec3& v) { return {v[0], v[1], v[2]}; }

// Eigenvectors are defined up to sign; fixing it makes the output
// reproducible across Eigen versions and input orders.
Vec3 canonical_direction(const Eigen::Vector3d& v) {
  Eigen::Index k = 0;
  for (Eigen::Index i = 1; i < 3; ++i)
    if (std::abs(v[i]) > std::abs(v[k])) k = i;
  const double s = v[k] < 0.0 ? -1.0 : 1.0;
  return {s * v[0], s * v[1], s * v[2]};
}

struct Link {
  std::size_t other = 0;   // index into StressChains::particles
  int side = 0;            // sign of l . e_1 at this particle
  double alignment = 0.0;  // |cos(l, e_1)| at this particle
};

}  // namespace

std::vector<ParticleStress> particle_stresses(const ContactFrame& frame) {
  const ParticleLookup lookup(frame.particles);
  const std::size_t n = frame.particles.size();
  std::vector<Eigen::Matrix3d> sum(n, Eigen::Matrix3d::Zero());
  std::vector<std::size_t> count(n, 0);

  const auto add_contact = [&](std::int64_t id, const Vec3& force, const Vec3& point) {
    const std::size_t slot = lookup.slot(id);
    const Particle& p = frame.particles[slot];
    const Vec3 l = minimum_image(frame, sub(point, p.position));
    sum[slot] += eig(force) * eig(l).transpose();
    ++count[slot];
  };
  for (const Contact& c : frame.contacts) {
    const Vec3 f = total_force(c);
    add_contact(c.id_a, f, c.point);
    if (!c.with_wall()) add_contact(c.id_b, {-f[0], -f[1], -f[2]}, c.point);
  }

  std::vector<ParticleStress> out;
  for (std::size_t slot = 0; slot < n; ++slot) {
    if (count[slot] == 0) continue;
    const Particle& p = frame.particles[slot];
    if (!(p.radius > 0.0)) {
      throw std::invalid_argument("stress chains: particle " + std::to_string(p.id) +
                                  " has a non-positive radius");
    }
    const double volume = 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
    const Eigen::Matrix3d sigma = -0.5 * (sum[slot] + sum[slot].transpose()) / volume;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(sigma);

    ParticleStress s;
    s.id = p.id;
    s.contact_count = count[slot];
    for (Eigen::Index i = 0; i < 3; ++i) {
      s.principal[static_cast<std::size_t>(i)] = solver.eigenvalues()[i];
      for (Eigen::Index j = 0; j < 3; ++j)
        s.tensor[static_cast<std::size_t>(3 * i + j)] = sigma(i, j);
    }
    s.major_direction = canonical_direction(solver.eigenvectors().col(2));
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(),
            [](const ParticleStress& a, const ParticleStress& b) { return a.id < b.id; });
  return out;
}

StressChains find_stress_chains(const ContactFrame& frame, const StressChainParams& params) {
  if (!(params.stress_factor >= 0.0) || !std::isfinite(params.stress_factor))
    throw std::invalid_argument("stress chains: stress_factor must be >= 0");
  if (!(params.max_angle_deg >= 0.0 && params.max_angle_deg <= 90.0))
    throw std::invalid_argument("stress chains: max_angle_deg must be in [0, 90]");

  StressChains out;
  out.particles = particle_stresses(frame);
  const std::size_t n = out.particles.size();
  if (n == 0) return out;
  double total = 0.0;
  for (const ParticleStress& s : out.particles) total += s.major();
  out.mean_major_stress = total / static_cast<double>(n);
  out.threshold = params.stress_factor * out.mean_major_stress;

  std::vector<bool> high(n);
  for (std::size_t i = 0; i < n; ++i) high[i] = out.particles[i].major() > out.threshold;
  const auto index_of = [&](std::int64_t id) {
    const auto it =
        std::lower_bound(out.particles.begin(), out.particles.end(), id,
                         [](const ParticleStress& s, std::int64_t v) { return s.id < v; });
    return static_cast<std::size_t>(it - out.particles.begin());
  };

  const ParticleLookup lookup(frame.particles);
  const double cos_max = std::cos(params.max_angle_deg * std::numbers::pi / 180.0);
  // A link exactly at max_angle_deg must not be decided by rounding.
  constexpr double tolerance = 1e-12;
  std::vector<std::vector<Link>> links(n);
  for (const Contact& c : frame.contacts) {
    if (c.with_wall()) continue;
    const std::size_t a = index_of(c.id_a), b = index_of(c.id_b);
    if (a == b || !high[a] || !high[b]) continue;
    const Vec3 la = minimum_image(frame, sub(c.point, lookup.at(c.id_a).position));
    const Vec3 lb = minimum_image(frame, sub(c.point, lookup.at(c.id_b).position));
    const double na = norm(la), nb = norm(lb);
    if (!(na > 0.0) || !(nb > 0.0)) continue;
    if (params.compressive_links_only && !(dot(total_force(c), la) < 0.0)) continue;
    const double ca = dot(la, out.particles[a].major_direction) / na;
    const double cb = dot(lb, out.particles[b].major_direction) / nb;
    if (std::abs(ca) < cos_max - tolerance || std::abs(cb) < cos_max - tolerance) continue;
    links[a].push_back({b, ca > 0.0 ? 1 : -1, std::abs(ca)});
    links[b].push_back({a, cb > 0.0 ? 1 : -1, std::abs(cb)});
  }

  std::vector<std::size_t> seeds;
  for (std::size_t i = 0; i < n; ++i)
    if (high[i]) seeds.push_back(i);
  std::stable_sort(seeds.begin(), seeds.end(), [&](std::size_t i, std::size_t j) {
    return out.particles[i].major() > out.particles[j].major();
  });

  std::vector<bool> used(n, false), in_chain(n, false);
  // The next particle from end q, leaving q on `side` of e_1(q); n if none.
  const auto next = [&](std::size_t q, int side) {
    std::size_t best = n;
    double best_alignment = -1.0;
    for (const Link& k : links[q]) {
      if (k.side != side || used[k.other] || in_chain[k.other]) continue;
      // links[q] lists duplicates of a pair's contacts and neighbours in
      // contact order; the id order (= index order) breaks ties.
      if (k.alignment > best_alignment || (k.alignment == best_alignment && k.other < best)) {
        best = k.other;
        best_alignment = k.alignment;
      }
    }
    return best;
  };
  // The side of r (reached from q) on which the chain goes on: opposite to
  // the link back to q.
  const auto onward_side = [&](std::size_t r, std::size_t q) {
    for (const Link& k : links[r])
      if (k.other == q) return -k.side;
    return 0;  // unreachable: links are stored on both ends
  };

  for (std::size_t seed : seeds) {
    if (used[seed]) continue;
    std::deque<std::size_t> chain{seed};
    in_chain[seed] = true;
    for (int direction : {1, -1}) {
      std::size_t q = seed;
      int side = direction;
      for (std::size_t r = next(q, side); r != n; r = next(q, side)) {
        if (direction > 0) {
          chain.push_back(r);
        } else {
          chain.push_front(r);
        }
        in_chain[r] = true;
        side = onward_side(r, q);
        q = r;
      }
    }
    for (std::size_t i : chain) in_chain[i] = false;
    if (chain.size() < params.min_length) continue;

    StressChain sc;
    double stress = 0.0;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const std::size_t i = chain[k];
      used[i] = true;
      sc.particle_ids.push_back(out.particles[i].id);
      stress += out.particles[i].major();
      if (k > 0) {
        const Vec3& x0 = lookup.at(out.particles[chain[k - 1]].id).position;
        const Vec3& x1 = lookup.at(out.particles[i].id).position;
        sc.length += norm(minimum_image(frame, sub(x1, x0)));
      }
    }
    sc.mean_stress = stress / static_cast<double>(chain.size());
    out.chains.push_back(std::move(sc));
  }
  return out;
}

}  // namespace jam::network
