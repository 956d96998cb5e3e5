// Particles that leave the box are taken out of the lists as they are (remove_departed)
// instead of by a rebuild. Every list entry, cap, wall slot and mark stays with its particle;
// followed by a rebuild, that gives the bits of the rebuild alone; without one, the same
// contacts with the same histories and the same forces up to the order of the sums; and a
// run in which particles leave all the time keeps the same bits at one and two threads with
// far fewer rebuilds than departures.
#include <gtest/gtest.h>
#include <omp.h>

#include <map>
#include <random>
#include <utility>

#include "sim/core/forces.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/neighbor_update.hpp"
#include "sim/core/parallel.hpp"
#include "sim/core/world.hpp"
#include "tests/support/scenes.hpp"

using namespace jam;
using namespace jam::test;

namespace test_remove_departed {

// A cohesive bed of slightly overlapping spheres on a rough base, with a blade behind it;
// drifting at `drift` towards the end of the box at x = 2 mm, where it leaves.
Scene drifting_bed(double drift, int layers = 9) {
  Scene s = sand_scene(Vec3(0, 0, -4e-4), Vec3(2e-3, 1e-3, 0.2e-3 + 0.124e-3 * layers));
  WallSpec rough;
  rough.kind = WallKind::rough_plane;
  rough.name = "base";
  rough.material = "sand";
  rough.top_z = 0.0;
  rough.cap_radius = 50e-6;
  rough.cap_spacing = 56e-6;
  s.walls.push_back(rough);
  WallSpec b;
  b.kind = WallKind::block;
  b.name = "blade";
  b.material = "sand";
  b.lower = Vec3(-0.3e-3, -1e-3, 0.15e-3);
  b.upper = Vec3(0.0, 2e-3, 3e-3);  // touching the first column's larger spheres
  b.motion.segments.push_back({0.0, 1.0, Vec3(drift, 0, 0), Vec3(drift, 0, 0)});
  s.walls.push_back(b);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ur(58e-6, 64e-6), uv(-0.02, 0.02);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < layers; ++k)
        add_particle(s, Vec3(0.062e-3 + 0.124e-3 * i, 0.062e-3 + 0.124e-3 * j, 0.062e-3 + 0.124e-3 * k), ur(rng),
                     Vec3(drift + uv(rng), uv(rng), uv(rng)));
  return s;
}

// Moves every seventh particle of the list's order out of the box (below it), as if it had
// just left: the removed slots are spread over the whole order, so every index is remapped.
std::size_t push_out(World& w) {
  std::size_t moved = 0;
  for (std::size_t i = 3; i < w.p.size(); i += 7, ++moved) w.p.x[i].z() = w.box.lower.z() - 1e-5;
  return moved;
}

template <class T>
void expect_equal(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_TRUE(a[k] == b[k]) << what << " [" << k << "]";
}

void expect_same_history(const std::vector<ContactHistory>& a, const std::vector<ContactHistory>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k].xi == b[k].xi) << what << " [" << k << "]";
    ASSERT_TRUE(a[k].m_roll == b[k].m_roll) << what << " [" << k << "]";
    ASSERT_EQ(a[k].sqrt_a, b[k].sqrt_a) << what << " [" << k << "]";
  }
}

World settled(double drift) {
  World w = make_world(drifting_bed(drift));
  advance(w, 1500);  // contacts, necks and cap contacts with histories of their own
  return w;
}

TEST(RemoveDeparted, FollowedByARebuildItGivesTheBitsOfTheRebuildAlone) {
  World base = settled(0.0);
  const std::size_t moved = push_out(base);
  World alone = base, compacted = base;
  rebuild_neighbors(alone);
  const std::size_t gone = remove_departed(compacted);
  ASSERT_EQ(gone, moved);
  rebuild_neighbors(compacted);
  EXPECT_EQ(alone.removed, compacted.removed);
  expect_equal(alone.removed_ids, compacted.removed_ids, "removed_ids");
  expect_equal(alone.p.id, compacted.p.id, "id");
  expect_equal(alone.p.x, compacted.p.x, "x");
  expect_equal(alone.p.v, compacted.p.v, "v");
  expect_equal(alone.nl.start, compacted.nl.start, "pairs start");
  expect_equal(alone.nl.j, compacted.nl.j, "pairs j");
  expect_equal(alone.nl.active, compacted.nl.active, "pairs active");
  expect_same_history(alone.nl.hist, compacted.nl.hist, "pairs hist");
  expect_equal(alone.caps.cap, compacted.caps.cap, "caps");
  expect_equal(alone.caps.active, compacted.caps.active, "caps active");
  expect_same_history(alone.caps.hist, compacted.caps.hist, "caps hist");
  expect_equal(alone.wall_contacts.active, compacted.wall_contacts.active, "wall contacts active");
  expect_same_history(alone.wall_contacts.hist, compacted.wall_contacts.hist, "wall contacts hist");
  // The contacts are there to be carried: the test would show nothing on a dry bed.
  std::size_t pair_contacts = 0, cap_contacts = 0, wall_contacts = 0;
  for (auto a : alone.nl.active) pair_contacts += a;
  for (auto a : alone.caps.active) cap_contacts += a;
  for (auto a : alone.wall_contacts.active) wall_contacts += a;
  EXPECT_GT(pair_contacts, alone.p.size() / 4);
  EXPECT_GT(cap_contacts, 10u);
  EXPECT_GT(wall_contacts, 3u);
}

// What a rebuild recomputes is checked here on its own: the compacted list, caps, wall slots,
// build positions and marks are those of the particles they belonged to.
TEST(RemoveDeparted, EveryListAndMarkStaysWithItsParticle) {
  World before = settled(0.0);
  push_out(before);
  World after = before;
  remove_departed(after);
  std::map<std::int64_t, std::size_t> was;
  for (std::size_t i = 0; i < before.p.size(); ++i) was[before.p.id[i]] = i;
  const std::size_t n = after.p.size(), n_old = before.p.size(), nw = after.walls.size();
  std::size_t checked_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t o = was.at(after.p.id[i]);
    ASSERT_TRUE(after.x_at_build[i] == before.x_at_build[o]);
    ASSERT_EQ(after.wall_near[i], before.wall_near[o]);
    for (std::size_t k = 0; k < nw; ++k) {
      ASSERT_EQ(after.wall_contacts.active[k * n + i], before.wall_contacts.active[k * n_old + o]);
      ASSERT_TRUE(after.wall_contacts.force[k * n + i] == before.wall_contacts.force[k * n_old + o]);
    }
    ASSERT_EQ(after.caps.start[i + 1] - after.caps.start[i], before.caps.start[o + 1] - before.caps.start[o]);
    for (std::uint32_t k = after.caps.start[i], q = before.caps.start[o]; k < after.caps.start[i + 1]; ++k, ++q) {
      ASSERT_EQ(after.caps.cap[k], before.caps.cap[q]);
      ASSERT_EQ(after.caps.active[k], before.caps.active[q]);
      ASSERT_TRUE(after.caps.force[k] == before.caps.force[q]);
      ASSERT_TRUE(after.caps.hist[k].xi == before.caps.hist[q].xi);
    }
    // Pair rows: sorted, partners above the row, each entry the old one of the same two ids.
    for (std::uint32_t k = after.nl.start[i]; k < after.nl.start[i + 1]; ++k) {
      const std::uint32_t j = after.nl.j[k];
      ASSERT_GT(j, i);
      if (k > after.nl.start[i]) {
        ASSERT_GT(j, after.nl.j[k - 1]);
      }
      const std::int64_t e = before.nl.find(static_cast<std::uint32_t>(o), static_cast<std::uint32_t>(was.at(after.p.id[j])));
      ASSERT_GE(e, 0);
      ASSERT_EQ(after.nl.active[k], before.nl.active[static_cast<std::size_t>(e)]);
      ASSERT_TRUE(after.nl.hist[k].xi == before.nl.hist[static_cast<std::size_t>(e)].xi);
      ASSERT_EQ(after.nl.hist[k].sqrt_a, before.nl.hist[static_cast<std::size_t>(e)].sqrt_a);
      // Results cleared until the next force pass; the reverse index points back at k.
      ASSERT_TRUE(after.nl.force_of(k) == PairList::no_force());
      ASSERT_EQ(after.nl.rev_entry[after.nl.rev_slot[k]], k);
      ++checked_pairs;
    }
  }
  // Every old entry between two kept particles is there.
  std::size_t kept_entries = 0;
  std::vector<bool> kept(n_old, false);
  for (std::size_t i = 0; i < n; ++i) kept[was.at(after.p.id[i])] = true;
  for (std::size_t o = 0; o < n_old; ++o)
    for (std::uint32_t k = before.nl.start[o]; k < before.nl.start[o + 1]; ++k) kept_entries += kept[o] && kept[before.nl.j[k]];
  EXPECT_EQ(checked_pairs, kept_entries);
  EXPECT_EQ(after.nl.entries(), kept_entries);
}

TEST(RemoveDeparted, WithoutARebuildTheSameContactsGiveTheSameForcesUpToTheOrderOfTheSums) {
  World base = settled(0.0);
  push_out(base);
  World alone = base, compacted = base;
  rebuild_neighbors(alone);
  remove_departed(compacted);
  compute_forces(alone);
  compute_forces(compacted);
  ASSERT_EQ(alone.p.size(), compacted.p.size());
  // Touching pairs by ids, with their histories.
  const auto contacts = [](const World& w) {
    std::map<std::pair<std::int64_t, std::int64_t>, double> out;
    for (std::size_t i = 0; i < w.p.size(); ++i)
      for (std::uint32_t k = w.nl.start[i]; k < w.nl.start[i + 1]; ++k)
        if (w.nl.active[k]) {
          const std::int64_t a = w.p.id[i], b = w.p.id[w.nl.j[k]];
          out[{std::min(a, b), std::max(a, b)}] = w.nl.hist[k].sqrt_a;
        }
    return out;
  };
  const auto ca = contacts(alone), cc = contacts(compacted);
  ASSERT_EQ(ca.size(), cc.size());
  for (const auto& [key, sqrt_a] : ca) {
    const auto it = cc.find(key);
    ASSERT_NE(it, cc.end()) << key.first << "-" << key.second;
    EXPECT_EQ(it->second, sqrt_a);
  }
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t i = 0; i < compacted.p.size(); ++i) at[compacted.p.id[i]] = i;
  double f_scale = 0.0;
  for (const Vec3& f : alone.p.force) f_scale = std::max(f_scale, f.norm());
  ASSERT_GT(f_scale, 0.0);
  for (std::size_t i = 0; i < alone.p.size(); ++i) {
    const std::size_t c = at.at(alone.p.id[i]);
    EXPECT_LE((alone.p.force[i] - compacted.p.force[c]).norm(), 1e-12 * f_scale) << "id " << alone.p.id[i];
    EXPECT_LE((alone.p.torque[i] - compacted.p.torque[c]).norm(), 1e-12 * f_scale * 1e-4) << "id " << alone.p.id[i];
  }
  for (std::size_t k = 0; k < alone.walls.size(); ++k)
    EXPECT_LE((alone.walls[k].force - compacted.walls[k].force).norm(), 1e-12 * f_scale) << alone.walls[k].name;
}

// 2,304 particles, of which some 500 leave: the loops stay above kParallelMin throughout.
std::vector<double> drift_run(int threads, std::int64_t& removed, std::int64_t& rebuilds, std::int64_t& departure_steps) {
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(threads);
  World w = make_world(drifting_bed(1.0, 18));
  const std::int64_t r0 = w.timers.rebuilds;
  departure_steps = 0;
  for (int s = 0; s < 1000; ++s) {
    const std::size_t before = w.p.size();
    advance(w);
    departure_steps += w.p.size() < before;
  }
  omp_set_num_threads(threads_before);
  EXPECT_GT(w.p.size(), kParallelMin);
  removed = w.removed;
  rebuilds = w.timers.rebuilds - r0;
  std::vector<double> out;
  for (std::size_t i = 0; i < w.p.size(); ++i) {
    out.push_back(static_cast<double>(w.p.id[i]));
    for (int k = 0; k < 3; ++k) out.push_back(w.p.x[i][k]), out.push_back(w.p.omega[i][k]);
  }
  return out;
}

TEST(RemoveDeparted, ARunThatLosesParticlesAllTheTimeHasTheSameBitsAtOneAndTwoThreads) {
  std::int64_t removed1 = 0, rebuilds1 = 0, departures1 = 0, removed2 = 0, rebuilds2 = 0, departures2 = 0;
  const auto one = drift_run(1, removed1, rebuilds1, departures1);
  const auto two = drift_run(2, removed2, rebuilds2, departures2);
  ASSERT_EQ(removed1, removed2);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.size(); ++k) differ += one[k] != two[k];
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(removed1, 100);
  // Each departure asked for a rebuild before; now most are served without one.
  EXPECT_GT(departures1, 20);
  EXPECT_LT(rebuilds1, departures1);
  RecordProperty("removed", static_cast<int>(removed1));
  RecordProperty("departure_steps", static_cast<int>(departures1));
  RecordProperty("rebuilds", static_cast<int>(rebuilds1));
}

}  // namespace test_remove_departed
