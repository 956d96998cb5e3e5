// The pooled claims on cases built in memory with planted answers: chains
// drawn from their own heap are not "larger" (over 200 null pools the test
// rejects at about its level) while chains of the larger classes are; sizes
// at or above the gap never count; persistent chains with larger size
// ratios are found, and start-of-motion events never enter.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "analysis/pool/jam_stability.hpp"
#include "analysis/pool/large_particles.hpp"
#include "analysis/stats/statistics.hpp"

namespace test_pool_claims {

using namespace jam;

// A case with a heap of 6 classes (100-350 um, more small than large), gap 400 um.
pool::PoolCase heap_case(const std::string& name) {
  pool::PoolCase c;
  c.name = name;
  c.dir = "/mem/" + name;
  c.gap = 400e-6;
  const double d[] = {100e-6, 150e-6, 200e-6, 250e-6, 300e-6, 350e-6};
  const std::size_t n[] = {400, 300, 200, 100, 50, 20};
  for (int k = 0; k < 6; ++k) c.classes.push_back({d[k], n[k], n[k] / 2});
  c.classes.push_back({450e-6, 10, 0});  // larger than the gap
  return c;
}

// Chains of `size` particles, each drawn from the heap (null) or from the upper half of its classes.
void add_chains(pool::PoolCase& c, std::size_t events, bool larger, std::mt19937_64& rng) {
  std::vector<double> pool_d;
  for (const auto& k : c.classes)
    if (k.diameter < *c.gap && (!larger || k.diameter >= 250e-6)) pool_d.insert(pool_d.end(), k.heap, k.diameter);
  for (std::size_t e = 0; e < events; ++e) {
    pool::PoolEvent ev;
    ev.jam_class = "short";
    ev.duration = 1e-3;
    pool::PrimaryChain ch;
    for (int k = 0; k < 3; ++k) {
      ch.ids.push_back(static_cast<std::int64_t>(10 * e + static_cast<std::size_t>(k)));
      ch.diameters.push_back(pool_d[stats::index_below(rng, pool_d.size())]);
    }
    ch.diameters.push_back(450e-6);  // one particle above the gap in every chain: never counted
    ch.ids.push_back(static_cast<std::int64_t>(10 * e + 9));
    ev.primary = ch;
    c.events.push_back(ev);
  }
}

TEST(PoolClaims, ChainsLargerThanTheHeapIsATestOverCases) {
  std::mt19937_64 rng(3);
  int rejected = 0;
  constexpr int pools = 200;
  for (int k = 0; k < pools; ++k) {
    std::vector<pool::PoolCase> cases;
    for (int c = 0; c < 6; ++c) {
      cases.push_back(heap_case("c" + std::to_string(k) + "_" + std::to_string(c)));
      add_chains(cases.back(), 5, false, rng);
    }
    std::vector<const pool::PoolCase*> ptr;
    for (const auto& c : cases) ptr.push_back(&c);
    const pool::LargeParticles l = pool::large_particles(ptr, 199, static_cast<std::uint64_t>(k));
    EXPECT_EQ(l.chain_particles_not_below_gap, 30u);
    EXPECT_EQ(l.chain_cases, 6u);
    rejected += l.p_chains_larger < 0.05 ? 1 : 0;
  }
  EXPECT_LE(rejected, 20) << "chains drawn from their heap were called larger in " << rejected << " of " << pools;

  std::vector<pool::PoolCase> cases;
  for (int c = 0; c < 6; ++c) {
    cases.push_back(heap_case("big" + std::to_string(c)));
    add_chains(cases.back(), 5, true, rng);
  }
  std::vector<const pool::PoolCase*> ptr;
  for (const auto& c : cases) ptr.push_back(&c);
  const pool::LargeParticles l = pool::large_particles(ptr, 999, 1);
  EXPECT_LT(l.p_chains_larger, 0.01);
  EXPECT_GT(l.chain_excess, 0.3);  // the upper classes' mean is about 1.7x the heap's
  ASSERT_TRUE(l.chain_excess_interval);
  EXPECT_LT(l.chain_excess_interval->first, l.chain_excess);
  // The class above the gap is in no column.
  for (const auto& row : l.rows) EXPECT_LT(row.diameter, 400e-6);
}

TEST(PoolClaims, PersistentChainsWithLargerRatiosAreFoundAndStartEventsLeftOut) {
  std::mt19937_64 rng(9);
  std::vector<pool::PoolCase> cases;
  for (int c = 0; c < 6; ++c) {
    pool::PoolCase k = heap_case("p" + std::to_string(c));
    for (int e = 0; e < 8; ++e) {
      pool::PoolEvent ev;
      ev.duration = 1e-3 * (1 + e);
      ev.jam_class = e >= 5 ? "long" : "short";
      pool::PrimaryChain ch;
      ch.ids = {1, 2};
      ch.diameters = {200e-6, 100e-6};
      ch.persistent = e % 2 == 0;
      ch.size_ratio = (ch.persistent ? 1.9 : 1.3) + 0.2 * static_cast<double>(stats::index_below(rng, 100)) / 100.0;
      ev.primary = ch;
      k.events.push_back(ev);
    }
    // A start-of-motion event with a huge ratio: it must not enter.
    pool::PoolEvent start = k.events.front();
    start.before_constant_speed = true;
    start.primary->size_ratio = 50.0;
    k.events.push_back(start);
    cases.push_back(k);
  }
  std::vector<const pool::PoolCase*> ptr;
  for (const auto& c : cases) ptr.push_back(&c);
  const pool::Stability s = pool::jam_stability(ptr, 999, 1);
  EXPECT_EQ(s.points.size(), 48u);
  EXPECT_EQ(s.n_persistent, 24u);
  EXPECT_LT(s.p_persistent_larger, 0.01);
  EXPECT_GT(s.median_persistent - s.median_fleeting, 0.4);
  const pool::Stability two = pool::jam_stability(ptr, 99, 1, pool::StabilityFilter{true});
  EXPECT_EQ(two.points.size(), 48u);  // every chain here has 2 particles
}

}  // namespace test_pool_claims
