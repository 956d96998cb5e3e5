// The same scene gives the same bits at 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "tests/support/scenes.hpp"
#include "sim/core/integrate.hpp"
#include "sim/core/world.hpp"

using namespace jam;
using namespace jam::test;

namespace test_determinism {
Scene settling_scene() {
  Scene s = sand_scene(Vec3(0, 0, 0), Vec3(4e-3, 3e-3, 4e-3));
  add_plane(s, "base", Vec3(0, 0, 0), Vec3(0, 0, 1));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ur(40e-6, 150e-6), uv(-0.05, 0.05);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 12; ++k)
        add_particle(s, Vec3(0.17e-3 + 0.32e-3 * i, 0.17e-3 + 0.33e-3 * j, 0.17e-3 + 0.32e-3 * k), ur(rng),
                     Vec3(uv(rng), uv(rng), uv(rng)), Vec3(uv(rng), uv(rng), uv(rng)) * 1e4);
  return s;  // the paper's full law: JKR, friction, rolling resistance
}

std::vector<double> run(int threads) {
  omp_set_num_threads(threads);
  World w = make_world(settling_scene());
  advance(w, 4000);
  std::vector<double> out(w.p.size() * 6);
  for (std::size_t i = 0; i < w.p.size(); ++i) {
    const auto id = static_cast<std::size_t>(w.p.id[i]);
    for (int k = 0; k < 3; ++k) {
      out[id * 6 + k] = w.p.x[i][k];
      out[id * 6 + 3 + k] = w.p.omega[i][k];
    }
  }
  return out;
}

TEST(Determinism, SameBitsAtOneAndTwoThreads) {
  const auto one = run(1);
  const auto two = run(2);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.size(); ++k) differ += one[k] != two[k] ? 1 : 0;
  EXPECT_EQ(differ, 0u);
  // And the run did something: particles moved from their lattice sites.
  EXPECT_NE(one[2], 0.17e-3);
}

}  // namespace test_determinism
