// The size a chunk's filters give back, checked before libhdf5 reads the chunk: chunks
// deflated here with zlib through the pipelines jamscope and h5py write (shuffle, deflate,
// fletcher32), and the fuzz finding that made the check (a deflate stream of 32 bytes for
// a 576-byte chunk, which libhdf5 1.10.8 copied from as if whole).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/schema/h5_chunk_filters.hpp"
#include "tests/support/test_helpers.hpp"
#include "tests/fuzz/read_whole_dump.hpp"

namespace test_chunk_filters {

namespace fs = std::filesystem;
using jam::h5::filtered_chunk_problem;

constexpr int kDeflate = 1, kShuffle = 2, kFletcher = 3, kSzip = 4;

std::vector<unsigned char> deflated(std::size_t n) {
  std::vector<unsigned char> raw(n);
  for (std::size_t i = 0; i < n; ++i) raw[i] = static_cast<unsigned char>((i * 37) % 251);
  uLongf size = compressBound(static_cast<uLong>(n));
  std::vector<unsigned char> out(size);
  EXPECT_EQ(compress2(out.data(), &size, raw.data(), static_cast<uLong>(n), 6), Z_OK);
  out.resize(size);
  return out;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ChunkFilters, AWholeChunkPassesThroughEachPipeline) {
  EXPECT_EQ(filtered_chunk_problem(deflated(576), {kDeflate}, 0, 576), "");
  EXPECT_EQ(filtered_chunk_problem(deflated(576), {kShuffle, kDeflate}, 0, 576), "");
  std::vector<unsigned char> with_sum = deflated(576);
  with_sum.insert(with_sum.end(), {1, 2, 3, 4});  // fletcher32 appends its checksum last
  EXPECT_EQ(filtered_chunk_problem(with_sum, {kShuffle, kDeflate, kFletcher}, 0, 576), "");
  // Deflate skipped for this chunk (mask bit 1): stored as it was shuffled, whole.
  EXPECT_EQ(filtered_chunk_problem(std::vector<unsigned char>(576), {kShuffle, kDeflate}, 0b10, 576), "");
}

TEST(ChunkFilters, AChunkThatInflatesShortOrLongIsNamed) {
  EXPECT_EQ(filtered_chunk_problem(deflated(32), {kShuffle, kDeflate}, 0, 576),
            "a chunk that its filters restore to 32 bytes");
  EXPECT_EQ(filtered_chunk_problem(deflated(600), {kDeflate}, 0, 576),
            "a chunk that its filters restore to more than 576 bytes");
  // Counting stops past the chunk's size: a stream of 4 MB is not inflated to its end.
  EXPECT_EQ(filtered_chunk_problem(deflated(std::size_t{4} << 20), {kDeflate}, 0, 576),
            "a chunk that its filters restore to more than 576 bytes");
  std::vector<unsigned char> with_sum = deflated(100);
  with_sum.insert(with_sum.end(), {1, 2, 3, 4});
  EXPECT_EQ(filtered_chunk_problem(with_sum, {kDeflate, kFletcher}, 0, 576),
            "a chunk that its filters restore to 100 bytes");
  // Skipped deflate, but the bytes stored are not a whole chunk.
  EXPECT_EQ(filtered_chunk_problem(std::vector<unsigned char>(100), {kShuffle, kDeflate}, 0b10, 576),
            "a chunk that its filters restore to 100 bytes");
}

TEST(ChunkFilters, WhatLibhdf5ReportsItselfOrThisCheckCannotFollowPasses) {
  std::vector<unsigned char> broken = deflated(576);
  broken.resize(broken.size() / 2);  // ends mid-stream: libhdf5's inflate fails cleanly
  EXPECT_EQ(filtered_chunk_problem(broken, {kDeflate}, 0, 576), "");
  EXPECT_EQ(filtered_chunk_problem(std::vector<unsigned char>(40, 0xff), {kDeflate}, 0, 576), "");
  EXPECT_EQ(filtered_chunk_problem(deflated(32), {kSzip}, 0, 576), "");  // szip: not followed
  EXPECT_EQ(filtered_chunk_problem({1, 2}, {kFletcher}, 0, 576), "");     // no room for a checksum
}

TEST(DumpReaderFuzzFindings, AChunkThatInflatesShortIsRefusedBeforeTheRead) {
  const char* root = std::getenv("JAMSCOPE_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  const std::string path = (fs::path(root) / "tests/data/fuzz/fuzz_dump_bytes/short-inflated-chunk.h5").string();
  const std::string e = jam::testing::io_error_of([&] { (void)jam::fuzz::read_whole_dump(path); });
  EXPECT_TRUE(contains(e, path + ": /particles/grains/position/value: expected chunks that decompress to 576 bytes, "
                              "got a chunk that its filters restore to 32 bytes at address"))
      << e;
}

}  // namespace test_chunk_filters
