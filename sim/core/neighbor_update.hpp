#pragma once
// Keeps the neighbour structures valid: decides when the Verlet list is stale,
// removes particles that left the box, re-sorts particles by cell for memory
// locality and carries every contact history over to the new lists.
#include "sim/core/world.hpp"

namespace jam {

// Maximum displacement a particle may make before the list can miss a contact.
double rebuild_threshold(const World& world);
void rebuild_neighbors(World& world);
// Removes the particles that left the box (x or z) and counts them, keeping the order of the
// others and every list, history and mark of theirs: no search, no re-sorting. A rebuild
// right after it gives the bits of a rebuild alone. Returns how many were removed.
std::size_t remove_departed(World& world);
// Which walls each particle may reach before the next rebuild (World::wall_near).
void mark_walls_near(World& world);
// Marks them anew when a moving wall has used up its slack since the last marking.
void refresh_moving_wall_marks(World& world);

}  // namespace jam
