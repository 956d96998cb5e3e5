// What a chunk's filters give back, checked before libhdf5 reads the chunk. libhdf5 1.10.8
// takes whatever its filter pipeline returns as the chunk: a deflate stream that inflates
// to fewer bytes than a chunk holds is then copied from as if it were whole, past the end
// of its buffer (a fuzz finding: 32 bytes inflated for a 576-byte chunk, ASan
// heap-buffer-overflow in H5VM_memcpyvv under H5Dread). Plain C++ and zlib: no hdf5.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace jam::h5 {

// HDF5's identifiers of the filters this check can undo (H5Zpublic.h).
enum class ChunkFilter : int { deflate = 1, shuffle = 2, fletcher32 = 3 };

// Empty when the chunk stored as `stored`, written through `pipeline` (filter ids in the
// order they were applied; `mask` bit k set: filter k skipped for this chunk), gives back
// exactly `chunk_bytes`, or when the pipeline holds a filter other than deflate, shuffle
// and fletcher32, or when the deflate stream is broken (libhdf5 reports both itself).
// Otherwise what it gives back, in words.
std::string filtered_chunk_problem(const std::vector<unsigned char>& stored, const std::vector<int>& pipeline,
                                   unsigned mask, std::uint64_t chunk_bytes);

}  // namespace jam::h5
