#include "sim/core/parallel.hpp"
#include "sim/core/neighbor_update.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jam {

double rebuild_threshold(const World& world) { return 0.5 * (world.skin - world.detach_margin); }

namespace {

// A history vector is expressed for the row particle; swapping the roles of
// the two particles flips its sign.
void carry_pair_histories(const PairList& old, const std::vector<std::size_t>& order, PairList& nl) {
  const std::size_t n = nl.start.size() - 1;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const auto oi = static_cast<std::uint32_t>(order[i]);
    for (std::uint32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const auto oj = static_cast<std::uint32_t>(order[nl.j[k]]);
      const bool same = oi < oj;
      const std::int64_t e = same ? old.find(oi, oj) : old.find(oj, oi);
      if (e < 0 || !old.active[static_cast<std::size_t>(e)]) continue;
      ContactHistory h = old.hist[static_cast<std::size_t>(e)];
      if (!same) {
        h.xi = -h.xi;
        h.m_roll = -h.m_roll;
      }
      nl.hist[k] = h;
      nl.active[k] = 1;
    }
  }
}

// Calls f(cap) for each cap of the rough base within reach of particle i
// (radius + cap radius + skin), in a fixed order.
template <class F>
void for_each_cap_near(const World& world, std::size_t i, F&& f) {
  const RoughBase& rb = world.rough;
  const Vec3& x = world.p.x[i];
  const double r = world.p.radius[i];
  if (x.z() - r >= rb.top_z + world.skin) return;
  const double reach = r + rb.cap_radius + world.skin;
  // One extra pitch each side covers the caps' jitter (below half a pitch).
  const int ix0 = std::max(0, static_cast<int>(std::floor((x.x() - reach - rb.x0) / rb.pitch_x)) - 1);
  const int ix1 = std::min(rb.nx - 1, static_cast<int>(std::ceil((x.x() + reach - rb.x0) / rb.pitch_x)) + 1);
  const int iyc = static_cast<int>(std::floor((x.y() - rb.y0) / rb.pitch_y + 0.5));
  const int span = static_cast<int>(std::ceil(reach / rb.pitch_y)) + 1;
  // Each cap once, also when the reach covers the whole periodic width.
  const bool all_y = 2 * span + 1 >= rb.ny;
  const int ylo = all_y ? 0 : iyc - span, yhi = all_y ? rb.ny - 1 : iyc + span;
  for (int ix = ix0; ix <= ix1; ++ix)
    for (int iy = ylo; iy <= yhi; ++iy) {
      const int cy = ((iy % rb.ny) + rb.ny) % rb.ny;
      const auto c = static_cast<std::uint32_t>(ix * rb.ny + cy);
      if (world.box.separation(x, rb.centres[c]).norm() < reach) f(c);
    }
}

// Two passes over the particles, both parallel: count each row, then fill
// and sort it in place; rows are independent, so any thread count gives the
// same list.
void build_cap_list(const World& world, const CapList* old, const std::vector<std::size_t>& order, CapList& out) {
  const std::size_t n = world.p.size();
  out.start.assign(n + 1, 0);
  out.cap.clear();
  out.hist.clear();
  out.active.clear();
  out.force.clear();
  if (world.rough.empty()) return;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for_each_cap_near(world, i, [&](std::uint32_t) { ++count; });
    out.start[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] += out.start[i];
  out.cap.resize(out.start[n]);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = out.start[i];
    for_each_cap_near(world, i, [&](std::uint32_t c) { out.cap[k++] = c; });
    std::sort(out.cap.begin() + out.start[i], out.cap.begin() + out.start[i + 1]);
  }
  out.hist.assign(out.cap.size(), ContactHistory{});
  out.active.assign(out.cap.size(), 0);
  out.force.assign(out.cap.size(), Vec3::Zero());
  if (!old || old->start.empty()) return;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t oi = order[i];
    const auto ob = old->cap.begin() + old->start[oi], oe = old->cap.begin() + old->start[oi + 1];
    for (std::uint32_t k = out.start[i]; k < out.start[i + 1]; ++k) {
      const auto it = std::lower_bound(ob, oe, out.cap[k]);
      if (it == oe || *it != out.cap[k]) continue;
      const auto e = static_cast<std::size_t>(it - old->cap.begin());
      if (!old->active[e]) continue;
      out.hist[k] = old->hist[e];
      out.active[k] = 1;
    }
  }
}

}  // namespace

// A wall farther than the skin at a rebuild cannot be reached before the next one: particles
// move at most (skin - |delta_c|) / 2 until then. A moving wall (block, cone with a path) only
// translates, so its distance to a point changes by at most its own displacement: it is marked
// with a slack of one more skin, and marked anew (refresh_moving_wall_marks) once it has moved
// that far. A skipped wall is one whose contact would have returned at once (not active, no
// overlap), so the marks change no result, only the work.
namespace {
double moving_wall_slack(const World& world) { return world.skin; }

// The displacement since the rebuild is bounded as a minimum image, but walls are met at
// raw positions: a particle that crossed the periodic boundary in y is a width away from
// where it was built. So the nearest of the three images counts.
double nearest_image_distance(const World& world, const Wall& wall, const Vec3& x) {
  const double width = world.box.width_y();
  double d = wall_hit(wall, x).dist;
  for (const double shift : {-width, width}) d = std::min(d, wall_hit(wall, x + Vec3(0, shift, 0)).dist);
  return d;
}
}  // namespace

void mark_walls_near(World& world) {
  const std::size_t n = world.p.size(), nw = world.walls.size();
  world.wall_near.assign(n, 0);
  world.wall_mark_offset.resize(nw);
  const double slack = moving_wall_slack(world);
  for (std::size_t k = 0; k < nw; ++k) {
    const Wall& wall = world.walls[k];
    world.wall_mark_offset[k] = wall.offset;
    if (wall.kind == WallKind::rough_plane) continue;
    const std::uint64_t bit = k < 64 ? std::uint64_t{1} << k : 0;
    const double reach = is_static_surface(wall) ? world.skin : world.skin + slack;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      const bool near = k >= 64 || world.wall_contacts.active[k * n + i] ||
                        nearest_image_distance(world, wall, world.x_at_build[i]) - world.p.radius[i] < reach;
      if (near) world.wall_near[i] |= bit;
    }
  }
}

void refresh_moving_wall_marks(World& world) {
  const double slack = moving_wall_slack(world);
  bool stale = world.wall_mark_offset.size() != world.walls.size();
  for (std::size_t k = 0; !stale && k < world.walls.size(); ++k)
    stale = !is_static_surface(world.walls[k]) &&
            (world.walls[k].offset - world.wall_mark_offset[k]).squaredNorm() > slack * slack;
  if (stale) mark_walls_near(world);
}

namespace {


// Rows of the kept particles, without the entries of removed partners (map: old index ->
// new, or kGone). map is increasing, so rows stay sorted and partners stay above their row.
constexpr std::uint32_t kGone = std::numeric_limits<std::uint32_t>::max();

// Which particles are still in the box (x or z; y is periodic); the others are counted as
// removed, in index order.
std::vector<std::uint8_t> count_departed(World& world) {
  const std::size_t n = world.p.size();
  std::vector<std::uint8_t> keep(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    if (!world.box.contains_xz(world.p.x[i])) {
      keep[i] = 0;
      ++world.removed;
      world.removed_ids.push_back(world.p.id[i]);
    }
  return keep;
}

void keep_pairs(const PairList& old, const std::vector<std::size_t>& order, const std::vector<std::uint32_t>& map,
                PairList& out) {
  const std::size_t n = order.size();
  out.start.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for (std::uint32_t k = old.start[order[i]]; k < old.start[order[i] + 1]; ++k) count += map[old.j[k]] != kGone;
    out.start[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] += out.start[i];
  const std::size_t m = out.start[n];
  out.j.resize(m);
  out.hist.resize(m);
  out.active.resize(m);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t e = out.start[i];
    for (std::uint32_t k = old.start[order[i]]; k < old.start[order[i] + 1]; ++k) {
      const std::uint32_t jj = map[old.j[k]];
      if (jj == kGone) continue;
      out.j[e] = jj;
      out.hist[e] = old.hist[k];
      out.active[e] = old.active[k];
      ++e;
    }
  }
  // Every touching entry's results are written again by the next force pass; the others
  // hold the cleared values, as after a rebuild.
  index_partners(out);
}

void keep_caps(CapList& caps, const std::vector<std::size_t>& order) {
  if (caps.start.empty()) return;
  CapList out;
  const std::size_t n = order.size();
  out.start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) out.start[i + 1] = out.start[i] + caps.start[order[i] + 1] - caps.start[order[i]];
  const std::size_t m = out.start[n];
  out.cap.resize(m);
  out.hist.resize(m);
  out.active.resize(m);
  out.force.resize(m);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t e = out.start[i];
    for (std::uint32_t k = caps.start[order[i]]; k < caps.start[order[i] + 1]; ++k, ++e) {
      out.cap[e] = caps.cap[k];
      out.hist[e] = caps.hist[k];
      out.active[e] = caps.active[k];
      out.force[e] = caps.force[k];
    }
  }
  caps = std::move(out);
}

void keep_wall_contacts(WallContacts& wc, std::size_t nw, std::size_t n_old, const std::vector<std::size_t>& order) {
  if (wc.hist.empty()) return;
  WallContacts out;
  const std::size_t n = order.size();
  out.hist.resize(nw * n);
  out.active.resize(nw * n);
  out.force.resize(nw * n);
  for (std::size_t k = 0; k < nw; ++k)
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
      out.hist[k * n + i] = wc.hist[k * n_old + order[i]];
      out.active[k * n + i] = wc.active[k * n_old + order[i]];
      out.force[k * n + i] = wc.force[k * n_old + order[i]];
    }
  wc = std::move(out);
}

}  // namespace

std::size_t remove_departed(World& world) {
  const std::size_t n_old = world.p.size();
  const std::vector<std::uint8_t> keep = count_departed(world);
  std::vector<std::size_t> order;
  order.reserve(n_old);
  std::vector<std::uint32_t> map(n_old, kGone);
  for (std::size_t i = 0; i < n_old; ++i)
    if (keep[i]) {
      map[i] = static_cast<std::uint32_t>(order.size());
      order.push_back(i);
    }
  if (order.size() == n_old) return 0;
  world.p.permute(order);
  gather_rows(world.x_at_build, order);
  gather_rows(world.wall_near, order);
  PairList out = std::move(world.nl_spare);
  keep_pairs(world.nl, order, map, out);
  world.nl_spare = std::move(world.nl);
  world.nl = std::move(out);
  keep_caps(world.caps, order);
  keep_wall_contacts(world.wall_contacts, world.walls.size(), n_old, order);
  return n_old - order.size();
}

void rebuild_neighbors(World& world) {
  const std::size_t n_old = world.p.size();
  // A particle that left the box in this step is removed (and counted) here too.
  const std::vector<std::uint8_t> keep = count_departed(world);
  std::vector<std::size_t> order;
  order.reserve(n_old);
  for (std::size_t i : cell_order(world.p, world.grid))
    if (keep[i]) order.push_back(i);

  PairList old_nl = std::move(world.nl);
  world.nl = std::move(world.nl_spare);  // build_pair_list sets every field anew
  CapList old_caps = std::move(world.caps);
  WallContacts old_walls = std::move(world.wall_contacts);
  const bool had_lists = !old_nl.start.empty();

  world.p.permute(order);
  const std::size_t n = world.p.size();
  world.x_at_build = world.p.x;
  build_pair_list(world.p, world.box, world.grid, world.skin, world.nl);
  if (had_lists) carry_pair_histories(old_nl, order, world.nl);
  build_cap_list(world, had_lists ? &old_caps : nullptr, order, world.caps);

  const std::size_t nw = world.walls.size();
  if (had_lists && !old_walls.hist.empty()) {
    world.wall_contacts = std::move(old_walls);
    keep_wall_contacts(world.wall_contacts, nw, n_old, order);
  } else {
    world.wall_contacts.hist.assign(nw * n, ContactHistory{});
    world.wall_contacts.active.assign(nw * n, 0);
    world.wall_contacts.force.assign(nw * n, Vec3::Zero());
  }
  mark_walls_near(world);
  world.nl_spare = std::move(old_nl);
  world.needs_rebuild = false;
  ++world.timers.rebuilds;
}

}  // namespace jam
