#include "sim/schema/h5_chunk_filters.hpp"

#include <zlib.h>

#include <array>
#include <limits>

namespace jam::h5 {
namespace {

// The size a deflate stream inflates to, counted through a small window (the stored bytes
// may claim anything; nothing of the output's size is allocated), and no further than
// `limit` + 1 bytes: past the chunk's size the answer is already "wrong". -1 when the
// stream is broken or does not end inside the stored bytes.
std::int64_t inflated_size(const unsigned char* data, std::size_t size, std::uint64_t limit) {
  z_stream z{};
  if (size > std::numeric_limits<uInt>::max() || inflateInit(&z) != Z_OK) return -1;
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = static_cast<uInt>(size);
  std::array<unsigned char, 65536> window;
  std::int64_t total = 0;
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = window.data();
    z.avail_out = static_cast<uInt>(window.size());
    rc = inflate(&z, Z_NO_FLUSH);
    total += static_cast<std::int64_t>(window.size() - z.avail_out);
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) rc = Z_BUF_ERROR;  // the input ran out mid-stream
    if (rc == Z_OK && static_cast<std::uint64_t>(total) > limit) {
      inflateEnd(&z);
      return total;
    }
  }
  inflateEnd(&z);
  return rc == Z_STREAM_END ? total : -1;
}

}  // namespace

std::string filtered_chunk_problem(const std::vector<unsigned char>& stored, const std::vector<int>& pipeline,
                                   unsigned mask, std::uint64_t chunk_bytes) {
  // Undo the filters last to first, as libhdf5 does, following the size; the bytes are
  // followed only as far as a deflate stream needs them (shuffle permutes, fletcher32 trims).
  std::size_t begin = 0, end = stored.size();
  bool have_bytes = true;
  std::uint64_t size = stored.size();
  for (std::size_t k = pipeline.size(); k > 0; --k) {
    const std::size_t f = k - 1;
    if (f < 32 && (mask >> f) & 1u) continue;  // skipped when this chunk was written
    switch (static_cast<ChunkFilter>(pipeline[f])) {
      case ChunkFilter::fletcher32:
        if (size < 4) return {};  // libhdf5 refuses it: a checksum it cannot find
        size -= 4;
        if (have_bytes) end -= 4;
        break;
      case ChunkFilter::shuffle:
        have_bytes = false;  // the size stays; the bytes are no longer the stream's
        break;
      case ChunkFilter::deflate: {
        if (!have_bytes) return {};  // a pipeline this check does not follow
        const std::int64_t n = inflated_size(stored.data() + begin, end - begin, chunk_bytes);
        if (n < 0) return {};  // a broken stream: libhdf5's inflate fails cleanly
        size = static_cast<std::uint64_t>(n);
        have_bytes = false;
        break;
      }
      default:
        return {};  // szip, n-bit, scale-offset or a plugin: not followed here
    }
  }
  if (size == chunk_bytes) return {};
  return size > chunk_bytes ? "a chunk that its filters restore to more than " + std::to_string(chunk_bytes) + " bytes"
                            : "a chunk that its filters restore to " + std::to_string(size) + " bytes";
}

}  // namespace jam::h5
