#pragma once
// What `jamscope analyse` asks of a dump, in the reader's own calls: open and check, every
// notes() line, the parameters, the first frames of each kind one at a time and in one
// batch, the last ones, and the whole wall signal. Capped at a few frames, so a file that
// declares millions of frames tests the reader rather than the fuzzer's patience.
#include <algorithm>
#include <cstddef>
#include <string>

#include "analysis/dump/dump_reader.hpp"

namespace jam::fuzz {

// Returns a sum of what was read, so nothing can be optimised away.
inline std::size_t read_whole_dump(const std::string& path) {
  const dump::Dump d = dump::open_dump(path);
  std::size_t sink = d.notes().size() + d.parameters().walls.size() + d.slot_count();
  const std::size_t particle_frames = d.particle_frame_count();
  for (std::size_t k = 0; k < particle_frames; k = k < 3 ? k + 1 : std::max(k + 1, particle_frames - 1)) {
    sink += d.read_particle_frame(k).size();
    sink += d.nearest_particle_frame(d.particle_times()[k]);
  }
  const std::size_t contact_frames = d.contact_frame_count();
  for (std::size_t k = 0; k < contact_frames; k = k < 3 ? k + 1 : std::max(k + 1, contact_frames - 1)) {
    sink += d.contact_count(k) + d.particle_frame_for_contact_frame(k);
    sink += d.read_contact_frame(k).contacts.size();
  }
  if (contact_frames > 0) sink += d.read_contact_frames(0, std::min<std::size_t>(contact_frames, 4)).size();
  if (d.has().timeseries) sink += d.read_timeseries().size();
  return sink;
}

}  // namespace jam::fuzz
