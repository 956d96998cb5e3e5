#pragma once
// Neighbour search: a cell list builds a half Verlet list (i < j) of every pair
// closer than r_i + r_j + skin; the list is reused until some particle has moved
// far enough that a new contact could be missed. Rows are sorted by j so that
// contact histories can be found again after a rebuild by binary search.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/geometry/box.hpp"
#include "sim/contact/contact_law.hpp"
#include "sim/core/particles.hpp"

namespace jam {

struct PairList {
  std::vector<std::uint32_t> start;  // n + 1 row offsets
  std::vector<std::uint32_t> j;      // partner of each entry (j > row)
  // Reverse index: the entries in which particle p is the partner j, in entry order
  // (slots rev_start[p] .. rev_start[p + 1]); rev_slot[k] is entry k's slot.
  std::vector<std::uint32_t> rev_start;
  std::vector<std::uint32_t> rev_entry;
  std::vector<std::uint32_t> rev_slot;
  // Contact memory, one per entry.
  std::vector<ContactHistory> hist;
  std::vector<std::uint8_t> active;
  // This step's results for the partner's side, one per reverse slot, so that the
  // per-particle gather reads them in order (the row particle's side is summed in the
  // pair loop itself). An entry that is not in contact holds +0 force and -0 torque,
  // which leave any sum's bits as they are: the gather needs no test.
  std::vector<Vec3> force;     // on the row particle (the partner gets -force)
  std::vector<Vec3> torque_j;  // on the partner

  // Entry k's results, and their reset when the contact ends.
  const Vec3& force_of(std::uint32_t k) const { return force[rev_slot[k]]; }
  const Vec3& torque_j_of(std::uint32_t k) const { return torque_j[rev_slot[k]]; }
  // What an entry out of contact holds (see above): the gather subtracts the force
  // (x - (+0) = x) and adds the torque (x + (-0) = x), for every x, -0 included.
  static Vec3 no_force() { return Vec3::Zero(); }
  static Vec3 no_torque() { return Vec3::Constant(-0.0); }
  void clear_results(std::uint32_t k) {
    force[rev_slot[k]] = no_force();
    torque_j[rev_slot[k]] = no_torque();
  }

  std::size_t entries() const { return j.size(); }
  // Entry of pair (i, j) with i < j, or -1.
  std::int64_t find(std::uint32_t i, std::uint32_t jj) const;
};

// The cell grid covers the box in x and z (particles outside are clamped into the
// edge cells) and tiles the periodic width in y. Cells may be smaller than the
// interaction range: the search scans as many cells as each particle's reach needs.
struct CellGrid {
  Vec3 lower = Vec3::Zero();
  double cell_x = 0.0, cell_y = 0.0, cell_z = 0.0;
  int nx = 1, ny = 1, nz = 1;
  int cell_of(const Vec3& x) const;
};

CellGrid make_cell_grid(const Box& box, double min_cell);

// Order that sorts particles by cell (counting sort, stable): order[new] = old.
std::vector<std::size_t> cell_order(const Particles& p, const CellGrid& grid);

// Builds rows, reverse index and zeroed per-entry arrays for pairs closer than
// r_i + r_j + skin. Uses OpenMP over rows; the result does not depend on the
// thread count.
void build_pair_list(const Particles& p, const Box& box, const CellGrid& grid, double skin, PairList& out);

// rev_slot from rev_entry, and every entry's results cleared; false when rev_entry is not
// a permutation of the entries.
bool index_reverse_slots(PairList& nl);

// The reverse index (rev_start, rev_entry, rev_slot) of rows start/j, every entry's results
// cleared.
void index_partners(PairList& nl);

// O(N^2) reference for the tests: all pairs (i < j) closer than r_i + r_j + skin.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p, const Box& box,
                                                                       double skin);

}  // namespace jam
