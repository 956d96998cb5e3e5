#include "sim/core/parallel.hpp"
#include "sim/core/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>

#include "sim/core/simulation_error.hpp"

namespace jam {

namespace {

// An overlap past the smaller radius (its centre inside the other sphere) means
// the step is far too large or the state is broken; stop instead of writing
// garbage. Shallower deep overlaps are recorded (OverlapRecord).
constexpr double kMaxOverlapFraction = 1.0;
constexpr std::size_t kBlock = 512;  // particles per deterministic reduction block

inline double reduced(double a, double b) { return a * b / (a + b); }

void pair_forces(World& w, std::size_t& bad) {
  Particles& p = w.p;
  PairList& nl = w.nl;
  const std::size_t n = p.size();
  const double dt = w.dt;
  std::size_t first_bad = std::numeric_limits<std::size_t>::max();
  // The deepest overlap of this step: per thread, then the largest (ties to the
  // lowest i, so any thread count gives the same record).
  double deepest = 0.0;
  std::size_t deep_i = 0, deep_k = 0;
  std::int64_t deep_count = 0;
#pragma omp parallel if (n >= kParallelMin)
  {
    double my_deepest = 0.0;
    std::size_t my_i = 0, my_k = 0;
#pragma omp for schedule(static) reduction(min : first_bad) reduction(+ : deep_count) nowait
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = p.x[i];
      const double ri = p.radius[i];
      const int si = p.species[i];
      Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
      for (std::uint32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
        const std::uint32_t j = nl.j[k];
        const Vec3 d = w.box.separation(xi, p.x[j]);
        const double rsum = ri + p.radius[j];
        const double d2 = d.squaredNorm();
        if (!nl.active[k] && d2 >= rsum * rsum) continue;
        const PairParams& pp = w.pairs(si, p.species[j]);
        const double dist = std::sqrt(d2);
        const double overlap = rsum - dist;
        // One division gives R*, m* and I_r: 1/R* = 1/r_i + 1/r_j and alike.
        const double sr = p.inv_radius[i] + p.inv_radius[j];
        const double sm = p.inv_mass[i] + p.inv_mass[j];
        const double si_r = p.inv_roll_mass[i] + p.inv_roll_mass[j];
        const double q = 1.0 / (sr * sm * si_r * dist);
        const double r_eff = sm * si_r * dist * q;
        if (overlap < 0.0 && jkr_neck_broken(overlap, r_eff, pp.detach_k3)) {
          nl.active[k] = 0;  // the neck broke: the contact and its memory end
          nl.hist[k] = ContactHistory{};
          continue;
        }
        if (overlap > kDeepOverlapFraction * std::min(ri, p.radius[j])) {
          const double frac = overlap / std::min(ri, p.radius[j]);
          if (frac > kMaxOverlapFraction) first_bad = std::min(first_bad, i);
          ++deep_count;
          if (frac > my_deepest) {
            my_deepest = frac;
            my_i = i;
            my_k = k;
          }
        }
        nl.active[k] = 1;
        ContactGeometry g;
        g.n = d * (sr * sm * si_r * q);  // d / dist
        g.overlap = overlap;
        g.r_eff = r_eff;
        g.inv_r_eff = sr;
        g.m_eff = sr * si_r * dist * q;
        g.arm_i = ri - 0.5 * overlap;
        g.arm_j = p.radius[j] - 0.5 * overlap;
        g.inertia_r = sr * sm * dist * q;
        ContactMotion m{p.v[i], p.w[i], p.v[j], p.w[j], 0.5 * (p.w[i] + p.w[j]).dot(g.n)};
        const ContactResult r = evaluate_contact(pp, g, m, dt, nl.hist[k], pp.net_friction_pairs);
        fi += r.force_i;
        ti += r.torque_i;
        nl.force[k] = r.force_i;
        nl.torque_j[k] = r.torque_j;
      }
      p.f[i] = fi;
      p.t[i] = ti;
    }
#pragma omp critical(jam_deepest_overlap)
    if (my_deepest > deepest || (my_deepest == deepest && my_deepest > 0.0 && my_i < deep_i)) {
      deepest = my_deepest;
      deep_i = my_i;
      deep_k = my_k;
    }
  }
  bad = first_bad;
  OverlapRecord& rec = w.overlap;
  rec.deep_pair_steps += deep_count;
  if (deepest > rec.deepest) {
    rec.deepest = deepest;
    rec.step = w.step;
    rec.id_i = p.id[deep_i];
    rec.id_j = p.id[nl.j[deep_k]];
  }
}

// One particle against a flat or block wall, or a cap; accumulates into f, t
// and the wall's block sum.
struct WallAccumulator {
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
};

inline void wall_contact(const World& w, std::size_t i, const PairParams& pp, const Vec3& n, double overlap,
                         double r_eff, double arm_j, const Vec3& wall_velocity, ContactHistory& h,
                         std::uint8_t& active, Vec3& contact_force, WallAccumulator& acc, Vec3& wall_force) {
  const Particles& p = w.p;
  if (!active && overlap <= 0.0) return;
  if (overlap < 0.0 && jkr_neck_broken(overlap, r_eff, pp.detach_k3)) {
    active = 0;
    h = ContactHistory{};
    return;
  }
  active = 1;
  const double ri = p.radius[i];
  ContactGeometry g;
  g.n = n;
  g.overlap = overlap;
  g.r_eff = r_eff;
  g.inv_r_eff = 1.0 / r_eff;
  g.m_eff = p.mass[i];
  g.arm_i = arm_j > 0.0 ? ri - 0.5 * overlap : ri - overlap;
  g.arm_j = arm_j;
  g.inertia_r = p.inertia[i] + p.mass[i] * ri * ri;
  ContactMotion m{p.v[i], p.w[i], wall_velocity, Vec3::Zero(), 0.0};
  const ContactResult r = evaluate_contact(pp, g, m, w.dt, h, pp.net_friction_walls);
  acc.f += r.force_i;
  acc.t += r.torque_i;
  wall_force -= r.force_i;
  contact_force = r.force_i;
}

}  // namespace

void compute_forces(World& w) {
  Particles& p = w.p;
  const std::size_t n = p.size();
  std::size_t bad = std::numeric_limits<std::size_t>::max();
  pair_forces(w, bad);
  if (bad != std::numeric_limits<std::size_t>::max())
    throw SimulationError(w.step, p.id[bad], "overlap past the smaller particle radius (time step too large?)");

  PairList& nl = w.nl;
  const std::size_t nw = w.walls.size();
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  std::vector<Vec3> block_force(nblocks * nw, Vec3::Zero());
  const int rough_wall = w.rough.empty() ? -1 : w.rough.wall;

#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t b = 0; b < nblocks; ++b) {
    Vec3* wall_force = block_force.data() + b * nw;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      // Fixed order: the row side (summed in pair_forces), the partner side, gravity, walls.
      WallAccumulator acc{p.f[i], p.t[i]};
      for (std::uint32_t q = nl.rev_start[i]; q < nl.rev_start[i + 1]; ++q) {
        const std::uint32_t k = nl.rev_entry[q];
        if (nl.active[k]) {
          acc.f -= nl.force[k];
          acc.t += nl.torque_j[k];
        }
      }
      acc.f += p.mass[i] * w.gravity;
      const double ri = p.radius[i];
      const std::uint64_t near = w.wall_near[i];
      for (std::size_t wi = 0; wi < nw; ++wi) {
        const Wall& wall = w.walls[wi];
        if (wall.kind == WallKind::rough_plane || (wi < 64 && !((near >> wi) & 1u))) continue;
        const WallHit hit = wall.kind == WallKind::plane ? plane_hit(wall, p.x[i]) : block_hit(wall, p.x[i]);
        const std::size_t slot = wi * n + i;
        const PairParams& pp = w.pairs(p.species[i], wall.material);
        const Vec3 vel = wall.kind == WallKind::block ? wall.velocity : Vec3::Zero();
        wall_contact(w, i, pp, hit.n, ri - hit.dist, ri, 0.0, vel, w.wall_contacts.hist[slot],
                     w.wall_contacts.active[slot], w.wall_contacts.force[slot], acc, wall_force[wi]);
      }
      if (rough_wall >= 0) {
        const RoughBase& rb = w.rough;
        const PairParams& pp = w.pairs(p.species[i], w.walls[static_cast<std::size_t>(rough_wall)].material);
        const double r_eff = reduced(ri, rb.cap_radius);
        for (std::uint32_t k = w.caps.start[i]; k < w.caps.start[i + 1]; ++k) {
          const Vec3 d = w.box.separation(p.x[i], rb.centres[w.caps.cap[k]]);
          const double dist = d.norm();
          const double overlap = ri + rb.cap_radius - dist;
          if (!w.caps.active[k] && overlap <= 0.0) continue;
          wall_contact(w, i, pp, d / dist, overlap, r_eff, rb.cap_radius - 0.5 * overlap, Vec3::Zero(),
                       w.caps.hist[k], w.caps.active[k], w.caps.force[k], acc, wall_force[rough_wall]);
        }
      }
      p.f[i] = acc.f;
      p.t[i] = acc.t;
    }
  }
  for (std::size_t wi = 0; wi < nw; ++wi) {
    Vec3 total = Vec3::Zero();
    for (std::size_t b = 0; b < nblocks; ++b) total += block_force[b * nw + wi];
    w.walls[wi].force = total;
  }
}

}  // namespace jam
