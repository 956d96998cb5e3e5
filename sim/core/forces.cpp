#include "sim/core/parallel.hpp"
#include "sim/core/forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "sim/contact/contact_batch.hpp"
#include "sim/core/neighbor_update.hpp"
#include "sim/core/simulation_error.hpp"

namespace jam {

namespace {

// An overlap past the smaller radius (its centre inside the other sphere) means
// the step is far too large or the state is broken; stop instead of writing
// garbage. Shallower deep overlaps are recorded (OverlapRecord).
constexpr double kMaxOverlapFraction = 1.0;
constexpr std::size_t kBlock = 512;  // particles per deterministic reduction block

inline double reduced(double a, double b) { return a * b / (a + b); }

// The deepest overlap seen by one thread, in its order of contacts.
struct DeepOverlap {
  double frac = 0.0;
  std::size_t i = 0, k = 0;
};

// The touching entries of a thread's rows are gathered into batches (contact_batch.hpp),
// evaluated lane by lane, and scattered back in entry order, so every particle sums its
// row in the same order as a plain loop over its entries would.
struct PairBatcher {
  explicit PairBatcher(World& target) : world(target) {}
  World& world;
  ContactBatch b;
  std::uint32_t row[ContactBatch::kLanes], entry[ContactBatch::kLanes], partner[ContactBatch::kLanes];
  std::size_t first_bad = std::numeric_limits<std::size_t>::max();
  std::int64_t deep_count = 0;
  DeepOverlap deep;

  // Writes entry k into the next lane, which it keeps only when `touching`: no branch to
  // mispredict on whether a pair of the list touches. The pair's other inputs are read in
  // flush, for the touching lanes only (about half the entries of a settled bed).
  void add(std::size_t i, std::uint32_t k, std::uint32_t j, const Vec3& d, double d2, double rsum, bool touching) {
    const std::size_t l = b.size;
    b.size += touching;
    row[l] = static_cast<std::uint32_t>(i);
    entry[l] = k;
    partner[l] = j;
    b.dx[l] = d.x(), b.dy[l] = d.y(), b.dz[l] = d.z(), b.d2[l] = d2;
    b.rsum[l] = rsum;
    if (b.size == ContactBatch::kLanes) flush();
  }

  void flush() {
    if (b.size == 0) return;
    Particles& p = world.p;
    PairList& nl = world.nl;
    for (std::size_t l = 0; l < b.size; ++l) {
      const std::size_t i = row[l], j = partner[l];
      b.ri[l] = p.radius[i], b.rj[l] = p.radius[j];
      b.sr[l] = p.inv_radius[i] + p.inv_radius[j];
      b.sm[l] = p.inv_mass[i] + p.inv_mass[j];
      b.si_r[l] = p.inv_roll_mass[i] + p.inv_roll_mass[j];
    }
    contact_batch_geometry(b);
    // Necks that broke leave the batch; the others take their motion, history and constants.
    std::size_t kept = 0;
    for (std::size_t l = 0; l < b.size; ++l) {
      const std::size_t i = row[l];
      const std::uint32_t k = entry[l];
      const std::uint32_t j = partner[l];
      const PairParams& pp = world.pairs(p.species[i], p.species[j]);
      const double overlap = b.overlap[l];
      if (overlap < 0.0 && jkr_neck_broken(overlap, b.r_eff[l], pp.detach_k3)) {
        nl.active[k] = 0;  // the neck broke: the contact and its memory end
        nl.hist[k] = ContactHistory{};
        nl.clear_results(k);
        continue;
      }
      const double r_min = std::min(b.ri[l], b.rj[l]);
      if (overlap > kDeepOverlapFraction * r_min) {
        const double frac = overlap / r_min;
        if (frac > kMaxOverlapFraction) first_bad = std::min(first_bad, i);
        ++deep_count;
        if (frac > deep.frac) deep = {frac, i, k};
      }
      nl.active[k] = 1;
      if (kept != l) move_lane(l, kept);
      b.set_motion(kept, p.v[i], p.omega[i], p.v[j], p.omega[j]);
      b.set_history(kept, nl.hist[k]);
      b.set_params(kept, pp, pp.net_friction_pairs);
      ++kept;
    }
    b.size = kept;
    contact_batch_law(b, world.dt);
    for (std::size_t l = 0; l < kept; ++l) {
      const std::size_t i = row[l];
      const std::uint32_t k = entry[l];
      nl.hist[k] = b.history(l);
      const Vec3 f = b.force_i(l);
      p.force[i] += f;
      p.torque[i] += b.torque_i(l);
      const std::uint32_t q = nl.rev_slot[k];
      nl.force[q] = f;
      nl.torque_j[q] = b.torque_j(l);
    }
    b.size = 0;
  }

  // The geometry a lane keeps when an earlier lane of the batch left it.
  void move_lane(std::size_t from, std::size_t to) {
    row[to] = row[from];
    entry[to] = entry[from];
    partner[to] = partner[from];
    b.nx[to] = b.nx[from], b.ny[to] = b.ny[from], b.nz[to] = b.nz[from];
    b.overlap[to] = b.overlap[from], b.r_eff[to] = b.r_eff[from], b.m_eff[to] = b.m_eff[from];
    b.inertia_r[to] = b.inertia_r[from], b.arm_i[to] = b.arm_i[from], b.arm_j[to] = b.arm_j[from];
    b.sr[to] = b.sr[from];
  }
};

void pair_forces(World& world, std::size_t& bad) {
  Particles& p = world.p;
  PairList& nl = world.nl;
  const std::size_t n = p.size();
  std::size_t first_bad = std::numeric_limits<std::size_t>::max();
  // The deepest overlap of this step: per thread, then the largest (ties to the
  // lowest i, so any thread count gives the same record).
  DeepOverlap deepest;
  std::int64_t deep_count = 0;
#pragma omp parallel if (n >= kParallelMin)
  {
    // Heap, not stack: a batch is some 40 KB, more than a worker thread may have to spare.
    auto batcher = std::make_unique<PairBatcher>(world);
    PairBatcher& pb = *batcher;
    // Local copies: the batch's stores could alias the vectors' own members, and the
    // compiler would reload every pointer and the box for each entry.
    const Box box = world.box;
    const Vec3* const x = p.x.data();
    const double* const radius = p.radius.data();
    const std::uint32_t* const start = nl.start.data();
    const std::uint32_t* const partner = nl.j.data();
    const std::uint8_t* const active = nl.active.data();
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      p.force[i] = Vec3::Zero();
      p.torque[i] = Vec3::Zero();
      const Vec3 xi = x[i];
      const double ri = radius[i];
      const std::uint32_t end = start[i + 1];
      for (std::uint32_t k = start[i]; k < end; ++k) {
        const std::uint32_t j = partner[k];
        const Vec3 d = box.separation(xi, x[j]);
        const double rsum = ri + radius[j];
        const double d2 = d.squaredNorm();
        pb.add(i, k, j, d, d2, rsum, (active[k] != 0) | (d2 < rsum * rsum));
      }
    }
    pb.flush();
#pragma omp critical(jam_deepest_overlap)
    {
      first_bad = std::min(first_bad, pb.first_bad);
      deep_count += pb.deep_count;
      const DeepOverlap& mine = pb.deep;
      if (mine.frac > deepest.frac || (mine.frac == deepest.frac && mine.frac > 0.0 && mine.i < deepest.i))
        deepest = mine;
    }
  }
  bad = first_bad;
  OverlapRecord& rec = world.overlap;
  rec.deep_pair_steps += deep_count;
  if (deepest.frac > rec.deepest) {
    rec.deepest = deepest.frac;
    rec.step = world.step;
    rec.id_i = p.id[deepest.i];
    rec.id_j = p.id[nl.j[deepest.k]];
  }
}

// The wall and cap contacts of a block of particles, batched as the pairs are: each
// contact's result is kept in the order the contacts were met (particle by particle, walls
// in their order, then caps), and the per-particle sums then consume them in that order.
struct WallResult {
  std::uint32_t i;
  std::int32_t wall;
  Vec3 f, t;
};

struct WallBatcher {
  explicit WallBatcher(const World& target) : world(target) {}
  const World& world;
  ContactBatch b;
  ContactHistory* hist[ContactBatch::kLanes] = {};
  Vec3* force_out[ContactBatch::kLanes] = {};
  std::size_t result[ContactBatch::kLanes] = {};
  std::vector<WallResult> results;

  // One particle against a flat or block wall, or a cap (arm_j > 0), as evaluate_contact
  // takes it: a partner of infinite mass that does not spin.
  void add(std::size_t i, std::int32_t wall, const PairParams& pp, const Vec3& n, double overlap, double r_eff,
           double arm_j, const Vec3& wall_velocity, ContactHistory& h, std::uint8_t& active, Vec3& contact_force) {
    const Particles& p = world.p;
    if (!active && overlap <= 0.0) return;
    if (overlap < 0.0 && jkr_neck_broken(overlap, r_eff, pp.detach_k3)) {
      active = 0;
      h = ContactHistory{};
      return;
    }
    active = 1;
    const double ri = p.radius[i];
    const std::size_t l = b.size++;
    b.nx[l] = n.x(), b.ny[l] = n.y(), b.nz[l] = n.z();
    b.overlap[l] = overlap;
    b.r_eff[l] = r_eff;
    b.sr[l] = 1.0 / r_eff;
    b.m_eff[l] = p.mass[i];
    b.arm_i[l] = arm_j > 0.0 ? ri - 0.5 * overlap : ri - overlap;
    b.arm_j[l] = arm_j;
    b.inertia_r[l] = p.inertia[i] + p.mass[i] * ri * ri;
    b.set_motion(l, p.v[i], p.omega[i], wall_velocity, Vec3::Zero(), false);
    b.set_history(l, h);
    b.set_params(l, pp, pp.net_friction_walls);
    hist[l] = &h;
    force_out[l] = &contact_force;
    result[l] = results.size();
    results.push_back({static_cast<std::uint32_t>(i), wall, Vec3::Zero(), Vec3::Zero()});
    if (b.size == ContactBatch::kLanes) flush();
  }

  void flush() {
    if (b.size == 0) return;
    contact_batch_law(b, world.dt);
    for (std::size_t l = 0; l < b.size; ++l) {
      *hist[l] = b.history(l);
      const Vec3 f = b.force_i(l);
      *force_out[l] = f;
      results[result[l]].f = f;
      results[result[l]].t = b.torque_i(l);
    }
    b.size = 0;
  }
};

// Evaluates the wall and cap contacts of particles [begin, end) into wb.results.
void wall_contacts_of_block(World& world, std::size_t begin, std::size_t end, WallBatcher& wb) {
  Particles& p = world.p;
  const std::size_t n = p.size();
  const std::size_t nw = world.walls.size();
  const int rough_wall = world.rough.empty() ? -1 : world.rough.wall;
  wb.results.clear();
  for (std::size_t i = begin; i < end; ++i) {
    const double ri = p.radius[i];
    const std::uint64_t near = world.wall_near[i];
    for (std::size_t wi = 0; wi < nw; ++wi) {
      const Wall& wall = world.walls[wi];
      if (wall.kind == WallKind::rough_plane || (wi < 64 && !((near >> wi) & 1u))) continue;
      const WallHit hit = wall_hit(wall, p.x[i]);
      const std::size_t slot = wi * n + i;
      const PairParams& pp = world.pairs(p.species[i], wall.material);
      const Vec3 vel = wall.velocity;  // zero for a wall that never moves
      wb.add(i, static_cast<std::int32_t>(wi), pp, hit.n, ri - hit.dist, ri, 0.0, vel, world.wall_contacts.hist[slot],
             world.wall_contacts.active[slot], world.wall_contacts.force[slot]);
    }
    if (rough_wall >= 0 && world.caps.start[i] != world.caps.start[i + 1]) {
      const RoughBase& rb = world.rough;
      const PairParams& pp = world.pairs(p.species[i], world.walls[static_cast<std::size_t>(rough_wall)].material);
      const double r_eff = reduced(ri, rb.cap_radius);
      // Most caps in reach do not touch: |d|^2 clearly past (r + R)^2 (by far more than the
      // rounding of the square root) is a cap that the exact test below would skip too.
      const double touch = ri + rb.cap_radius;
      const double clear2 = touch * touch * (1.0 + 1e-12);
      for (std::uint32_t k = world.caps.start[i]; k < world.caps.start[i + 1]; ++k) {
        const Vec3 d = world.box.separation(p.x[i], rb.centres[world.caps.cap[k]]);
        const double d2 = d.squaredNorm();
        if (!world.caps.active[k] && d2 > clear2) continue;
        const double dist = std::sqrt(d2);
        const double overlap = ri + rb.cap_radius - dist;
        if (!world.caps.active[k] && overlap <= 0.0) continue;
        wb.add(i, rough_wall, pp, d / dist, overlap, r_eff, rb.cap_radius - 0.5 * overlap, Vec3::Zero(),
               world.caps.hist[k], world.caps.active[k], world.caps.force[k]);
      }
    }
  }
  wb.flush();
}

// kClose: also the step's closing half kick, done in the same pass over the particles as
// their sums (the same operations in the same order as a separate pass), and the first
// particle by index whose state is not finite.
template <bool kClose>
std::size_t forces_and_sums(World& world) {
  Particles& p = world.p;
  const std::size_t n = p.size();
  refresh_moving_wall_marks(world);
  std::size_t bad = std::numeric_limits<std::size_t>::max();
  const double t0 = omp_get_wtime();
  pair_forces(world, bad);
  world.timers.pairs += omp_get_wtime() - t0;
  if (bad != std::numeric_limits<std::size_t>::max())
    throw SimulationError(world.step, p.id[bad], "overlap past the smaller particle radius (time step too large?)");

  PairList& nl = world.nl;
  const std::size_t nw = world.walls.size();
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  std::vector<Vec3> block_force(nblocks * nw, Vec3::Zero());
  const double half_dt = 0.5 * world.dt;
  std::size_t not_finite = std::numeric_limits<std::size_t>::max();

#pragma omp parallel if (n >= kParallelMin)
  {
    auto batcher = std::make_unique<WallBatcher>(world);
    WallBatcher& wb = *batcher;
#pragma omp for schedule(static) reduction(min : not_finite)
    for (std::size_t b = 0; b < nblocks; ++b) {
      Vec3* wall_force = block_force.data() + b * nw;
      const std::size_t begin = b * kBlock, end = std::min(n, (b + 1) * kBlock);
      wall_contacts_of_block(world, begin, end, wb);
      std::size_t r = 0;
      for (std::size_t i = begin; i < end; ++i) {
        // Fixed order: the row side (summed in pair_forces), the partner side, gravity, walls.
        Vec3 f = p.force[i], t = p.torque[i];
        for (std::uint32_t q = nl.rev_start[i]; q < nl.rev_start[i + 1]; ++q) {
          f -= nl.force[q];
          t += nl.torque_j[q];
        }
        f += p.mass[i] * world.gravity;
        for (; r < wb.results.size() && wb.results[r].i == i; ++r) {
          const WallResult& c = wb.results[r];
          f += c.f;
          t += c.t;
          wall_force[c.wall] -= c.f;
        }
        p.force[i] = f;
        p.torque[i] = t;
        if constexpr (kClose) {
          p.v[i] += (half_dt * p.inv_mass[i]) * f;
          p.omega[i] += (half_dt * p.inv_inertia[i]) * t;
          if (!(p.x[i].allFinite() && p.v[i].allFinite() && p.omega[i].allFinite()))
            not_finite = std::min(not_finite, i);
        }
      }
    }
  }
  for (std::size_t wi = 0; wi < nw; ++wi) {
    Vec3 total = Vec3::Zero();
    for (std::size_t b = 0; b < nblocks; ++b) total += block_force[b * nw + wi];
    world.walls[wi].force = total;
  }
  return not_finite;
}

}  // namespace

void compute_forces(World& world) { forces_and_sums<false>(world); }

std::size_t compute_forces_and_close_step(World& world) { return forces_and_sums<true>(world); }

}  // namespace jam
