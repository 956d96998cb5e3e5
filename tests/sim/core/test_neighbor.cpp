// The cell list + Verlet list finds exactly the pairs a brute-force search
// finds, with periodic y, and the solver's contact sets match too.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/neighbor_list.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_neighbor {
Particles random_spheres(std::size_t n, const Box& box, std::uint64_t seed) {
  Particles p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(box.lower.x(), box.upper.x()), uy(box.lower.y(), box.upper.y()),
      uz(box.lower.z(), box.upper.z()), ur(40e-6, 210e-6);
  for (std::size_t i = 0; i < n; ++i)
    add_sphere(p, static_cast<std::int64_t>(i), Vec3(ux(rng), uy(rng), uz(rng)), Vec3::Zero(), Vec3::Zero(), ur(rng),
               2650.0, 0);
  return p;
}

TEST(Neighbor, CellListEqualsBruteForceWithPeriodicY) {
  Box box;
  box.lower = Vec3(0, 0, 0);
  box.upper = Vec3(4e-3, 3e-3, 2e-3);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Particles p = random_spheres(2000, box, seed);
    const double skin = 10e-6;
    // Cells as large as the largest range, and smaller ones (multi-cell reach).
    for (double cell : {2 * 210e-6 + skin, (2 * 210e-6 + skin) / 3, 50e-6}) {
    const CellGrid grid = make_cell_grid(box, cell);
    PairList nl;
    build_pair_list(p, box, grid, skin, nl);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
    for (std::uint32_t i = 0; i + 1 < nl.start.size(); ++i)
      for (std::uint32_t k = nl.start[i]; k < nl.start[i + 1]; ++k) got.emplace_back(i, nl.j[k]);
    const auto want = brute_force_pairs(p, box, skin);
    ASSERT_GT(want.size(), 1000u);
    EXPECT_EQ(got, want);
    // Some pairs cross the periodic boundary.
    std::size_t across = 0;
    for (auto [i, j] : want) across += std::abs(p.x[i].y() - p.x[j].y()) > 1.5e-3 ? 1 : 0;
    EXPECT_GT(across, 10u);
    // Reverse index holds every entry exactly once under its partner.
    std::vector<std::uint32_t> seen(nl.entries(), 0);
    for (std::uint32_t q = 0; q < nl.rev_entry.size(); ++q) ++seen[nl.rev_entry[q]];
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](auto c) { return c == 1; }));
    }
  }
}

TEST(Neighbor, SolverContactsEqualBruteForceContactsAfterMotion) {
  Scene s = sand_scene(Vec3(0, 0, 0), Vec3(4e-3, 3e-3, 4e-3));
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ur(40e-6, 100e-6), uv(-0.3, 0.3);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 13; ++j)
      for (int k = 0; k < 12; ++k)
        add_particle(s, Vec3(0.12e-3 + 0.23e-3 * i, 0.12e-3 + 0.23e-3 * j, 0.12e-3 + 0.23e-3 * k), ur(rng),
                     Vec3(uv(rng), uv(rng), uv(rng)));
  make_hertz(s);
  World w = make_world(s);
  std::size_t compared = 0;
  // Particles fall, collide and cross the periodic boundary; compare the contact
  // sets at several moments, over several list rebuilds.
  for (int round = 0; round < 6; ++round) {
    advance(w, 500);
    std::set<std::pair<std::int64_t, std::int64_t>> solver, brute;
    for (std::uint32_t i = 0; i + 1 < w.nl.start.size(); ++i)
      for (std::uint32_t k = w.nl.start[i]; k < w.nl.start[i + 1]; ++k)
        if (w.nl.active[k]) solver.insert(std::minmax(w.p.id[i], w.p.id[w.nl.j[k]]));
    for (auto [i, j] : brute_force_pairs(w.p, w.box, 0.0)) brute.insert(std::minmax(w.p.id[i], w.p.id[j]));
    EXPECT_EQ(solver, brute) << "round " << round;
    compared += brute.size();
  }
  EXPECT_GT(w.timers.rebuilds, 5);
  EXPECT_GT(compared, 50u);
}

}  // namespace test_neighbor
