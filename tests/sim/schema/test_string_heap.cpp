// Variable-length string attributes and the global heap that holds their text: the
// collection parser against collections built byte by byte, and the HDF5 layer against
// files whose heap or references were damaged where libhdf5 1.10.8 crashes or overruns
// (an object size past the collection, an index past its object table, a length shorter
// than its object). Each is an IoError naming the attribute, never a read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "sim/schema/errors.hpp"
#include "sim/schema/h5_file.hpp"
#include "sim/schema/h5_string_heap.hpp"
#include "tests/support/test_helpers.hpp"
#include "tests/fuzz/read_whole_dump.hpp"

namespace test_string_heap {

namespace fs = std::filesystem;
using jam::h5::HeapLayout;
using jam::h5::HeapReference;
using jam::h5::heap_object_problem;
using jam::testing::io_error_of;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void put_le(std::vector<unsigned char>& b, std::size_t at, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) b[at + i] = static_cast<unsigned char>(v >> (8 * i));
}

// A 4096-byte collection as libhdf5 lays it out: header, object 1 ("grain", 5 bytes, padded
// to 8), object 2 (12 bytes, padded to 16), then the free space to the end.
struct Collection {
  std::vector<unsigned char> bytes = std::vector<unsigned char>(4096, 0);
  std::size_t object1 = 16, object2 = 16 + 16 + 8;
  Collection() {
    std::memcpy(bytes.data(), "GCOL", 4);
    bytes[4] = 1;
    put_le(bytes, 8, 4096, 8);
    put_le(bytes, object1, 1, 2);
    put_le(bytes, object1 + 2, 1, 2);
    put_le(bytes, object1 + 8, 5, 8);
    std::memcpy(bytes.data() + object1 + 16, "grain", 5);
    put_le(bytes, object2, 2, 2);
    put_le(bytes, object2 + 8, 12, 8);
    const std::size_t free_at = object2 + 16 + 16;
    put_le(bytes, free_at, 0, 2);
    put_le(bytes, free_at + 8, 4096 - free_at, 8);
  }
};

TEST(StringHeap, AnIntactCollectionPassesForEachOfItsObjects) {
  const Collection c;
  const HeapLayout layout;
  EXPECT_EQ(heap_object_problem(c.bytes, layout, {5, 2048, 1}), "");
  EXPECT_EQ(heap_object_problem(c.bytes, layout, {12, 2048, 2}), "");
  EXPECT_EQ(heap_object_problem(c.bytes, layout, {0, 0, 0}), "");  // an empty string: no heap
  // A tail too short for an object header is free space, as libhdf5 takes it.
  Collection tail;
  put_le(tail.bytes, tail.object2 + 32 + 8, 4096 - (tail.object2 + 32) - 8, 8);
  EXPECT_EQ(heap_object_problem(tail.bytes, layout, {12, 2048, 2}), "");
}

TEST(StringHeap, EachDamageLibhdf5WouldTrustIsNamed) {
  const HeapLayout layout;
  auto problem = [&](const Collection& c, HeapReference r) { return heap_object_problem(c.bytes, layout, r); };
  const Collection good;
  // References that libhdf5 would follow out of bounds.
  EXPECT_TRUE(contains(problem(good, {5, 2048, 0}), "names object 0, the free space"));
  EXPECT_TRUE(contains(problem(good, {5, 2048, 3}), "names object 3, which the collection does not hold"));
  EXPECT_TRUE(contains(problem(good, {5, 2048, 60000}), "names object 60000"));
  EXPECT_TRUE(contains(problem(good, {2, 2048, 1}), "object 1 holds 5 bytes for a string of 2"));
  EXPECT_TRUE(contains(problem(good, {4000, 2048, 1}), "object 1 holds 5 bytes for a string of 4000"));
  // Collections that libhdf5 would decode past their end or loop on.
  Collection c = good;
  put_le(c.bytes, c.object1 + 8, std::uint64_t{1} << 30, 8);
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}),
                       "the global heap collection at address 2048: object 1 declares 1073741824 bytes, past the "
                       "collection's end (4096 bytes)"));
  EXPECT_TRUE(contains(problem(c, {12, 2048, 2}), "object 1 declares"));  // any object spoils the collection
  c = good;
  put_le(c.bytes, c.object2 + 8, 4096 - c.object2 - 16 + 1, 8);  // fits itself, not with header and padding
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "object 2 runs past the collection's end"));
  c = good;
  put_le(c.bytes, c.object2 + 32 + 8, 0, 8);  // a free space of 0 bytes: libhdf5 loops for ever
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "its free space declares 0 bytes, less than its own header"));
  c = good;
  c.bytes[0] = 'X';
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "no global heap collection (signature GCOL) at address 2048"));
  c = good;
  c.bytes[4] = 2;
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "has version 2 (libhdf5 knows 1)"));
  c = good;
  put_le(c.bytes, 8, 1024, 8);
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "declares 1024 bytes (a collection holds at least 4096)"));
  c = good;
  put_le(c.bytes, 8, 8192, 8);
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "declares 8192 bytes, past the end of the file"));
  put_le(c.bytes, 8, std::uint64_t{1} << 40, 8);
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "more than the 64 MiB"));
  c = good;
  c.bytes.resize(10);
  EXPECT_TRUE(contains(problem(c, {5, 2048, 1}), "cut short by the end of the file"));
}

// Bob Jenkins' lookup3 hash (hashlittle), which HDF5 uses as the checksum of its version-2
// metadata: a damaged reference in an object header is otherwise refused by its checksum
// before it reaches the heap check (an h5py file, version-1 headers, has none).
std::uint32_t lookup3(const unsigned char* k, std::size_t length) {
  auto rot = [](std::uint32_t x, int r) { return (x << r) | (x >> (32 - r)); };
  std::uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + static_cast<std::uint32_t>(length);
  auto word = [&](std::size_t i, std::size_t n) {
    std::uint32_t w = 0;
    for (std::size_t j = 0; j < n; ++j) w |= static_cast<std::uint32_t>(k[i + j]) << (8 * j);
    return w;
  };
  while (length > 12) {
    a += word(0, 4), b += word(4, 4), c += word(8, 4);
    a -= c, a ^= rot(c, 4), c += b;
    b -= a, b ^= rot(a, 6), a += c;
    c -= b, c ^= rot(b, 8), b += a;
    a -= c, a ^= rot(c, 16), c += b;
    b -= a, b ^= rot(a, 19), a += c;
    c -= b, c ^= rot(b, 4), b += a;
    length -= 12, k += 12;
  }
  if (length == 0) return c;
  a += word(0, std::min<std::size_t>(length, 4));
  if (length > 4) b += word(4, std::min<std::size_t>(length - 4, 4));
  if (length > 8) c += word(8, length - 8);
  c ^= b, c -= rot(b, 14);
  a ^= c, a -= rot(c, 11);
  b ^= a, b -= rot(a, 25);
  c ^= b, c -= rot(b, 16);
  a ^= c, a -= rot(c, 4);
  b ^= a, b -= rot(a, 14);
  c ^= b, c -= rot(b, 24);
  return c;
}

// The extent [begin, end) of the version-2 object header chunk 0 holding byte `at`, its
// checksum following at `end`; {0, 0} if `at` lies in none.
std::pair<std::size_t, std::size_t> object_header_around(const std::vector<unsigned char>& b, std::size_t at) {
  const std::string text(b.begin(), b.end());
  const std::size_t begin = text.rfind("OHDR", at);
  if (begin == std::string::npos || b[begin + 4] != 2) return {0, 0};
  const unsigned flags = b[begin + 5];
  std::size_t p = begin + 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
  const std::size_t width = std::size_t{1} << (flags & 3);
  std::size_t size = 0;
  for (std::size_t i = 0; i < width; ++i) size |= static_cast<std::size_t>(b[p + i]) << (8 * i);
  const std::size_t end = p + width + size;
  return at < end ? std::pair{begin, end} : std::pair<std::size_t, std::size_t>{0, 0};
}

// Files written by the HDF5 layer (variable-length strings, as h5py writes them), then
// damaged in the reference or in the heap.
class StringHeapFile : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (fs::temp_directory_path() /
             ("jamscope_heap_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5"))
                .string();
    auto f = jam::h5::File::create(path_);
    f.write_string_attribute("/", "unit", "metre_per_second");
    f.write_strings_attribute("/", "names", {"base", "", "blade"});
    f.close();
    std::ifstream in(path_, std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), {});
    const std::string text(bytes_.begin(), bytes_.end());
    heap_ = text.find("GCOL");
    ASSERT_NE(heap_, std::string::npos) << "no global heap: strings are not variable-length";
    // The reference of "metre_per_second": its length (16), then the heap address.
    std::string ref(12, '\0');
    for (int i = 0; i < 4; ++i) ref[i] = static_cast<char>(16 >> (8 * i));
    for (int i = 0; i < 8; ++i) ref[4 + i] = static_cast<char>(static_cast<std::uint64_t>(heap_) >> (8 * i));
    reference_ = text.find(ref);
    ASSERT_NE(reference_, std::string::npos);
    ASSERT_EQ(text.find(ref, reference_ + 1), std::string::npos);
    const std::vector<unsigned char> b(bytes_.begin(), bytes_.end());
    header_ = object_header_around(b, reference_);
    ASSERT_GT(header_.second, 0u) << "the reference is not in a version-2 object header";
    std::uint32_t stored = 0;
    for (int i = 0; i < 4; ++i) stored |= static_cast<std::uint32_t>(b[header_.second + i]) << (8 * i);
    ASSERT_EQ(lookup3(b.data() + header_.first, header_.second - header_.first), stored)
        << "the checksum is not lookup3 as written here";
  }
  void TearDown() override { fs::remove(path_); }

  // Writes the damaged copy and returns the error of reading "unit", or "" if it read.
  std::string read_damaged(std::size_t at, std::uint64_t value, std::size_t bytes) {
    std::vector<unsigned char> b(bytes_.begin(), bytes_.end());
    put_le(b, at, value, bytes);
    if (at >= header_.first && at < header_.second)
      put_le(b, header_.second, lookup3(b.data() + header_.first, header_.second - header_.first), 4);
    std::ofstream(path_, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return io_error_of([&] { (void)jam::h5::File::open(path_).read_string_attribute("/", "unit"); });
  }

  std::string path_;
  std::vector<char> bytes_;
  std::size_t heap_ = 0, reference_ = 0;
  std::pair<std::size_t, std::size_t> header_{0, 0};
};

TEST_F(StringHeapFile, IntactStringsReadBack) {
  const auto f = jam::h5::File::open(path_);
  EXPECT_EQ(f.read_string_attribute("/", "unit"), "metre_per_second");
  EXPECT_EQ(f.read_strings_attribute("/", "names"), (std::vector<std::string>{"base", "", "blade"}));
}

TEST_F(StringHeapFile, DamagedReferencesAreRefusedBeforeLibhdf5ReadsThem) {
  const std::size_t length = reference_, index = reference_ + 12;
  // Each of these crashed, or copied past a buffer, inside H5Aread of libhdf5 1.10.8.
  std::string e = read_damaged(index, 60000, 4);
  EXPECT_TRUE(contains(e, path_ + ": / attr unit: expected a string whose global heap object is intact")) << e;
  EXPECT_TRUE(contains(e, "names object 60000, which the collection does not hold (a damaged file)")) << e;
  e = read_damaged(length, 2, 4);
  EXPECT_TRUE(contains(e, "holds 16 bytes for a string of 2")) << e;
  e = read_damaged(index, 0, 4);
  EXPECT_TRUE(contains(e, "names object 0, the free space")) << e;
  e = read_damaged(length + 4, 1u << 30, 8);
  EXPECT_TRUE(contains(e, "a heap address 1073741824 past the end of the file")) << e;
}

TEST_F(StringHeapFile, ADamagedHeapIsRefusedBeforeLibhdf5ReadsIt) {
  // The first object's size field: 16 bytes of collection header, 8 into the object's.
  const std::string e = read_damaged(heap_ + 16 + 8, std::uint64_t{1} << 30, 8);
  EXPECT_TRUE(contains(e, path_ + ": / attr unit: expected a string whose global heap object is intact")) << e;
  EXPECT_TRUE(contains(e, "declares 1073741824 bytes, past the collection's end")) << e;
}

// The fuzz finding that made the writer go back to fixed-length strings for a while: a
// dump whose heap object size was damaged to 1 GiB (ASan: memcpy-param-overlap in H5HG_read).
TEST(DumpReaderFuzzFindings, ADamagedGlobalHeapObjectIsRefusedBeforeTheRead) {
  const char* root = std::getenv("JAMSCOPE_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  const std::string path = (fs::path(root) / "tests/data/h5/libhdf5-global-heap-overrun.h5").string();
  const std::string e = io_error_of([&] { (void)jam::fuzz::read_whole_dump(path); });
  EXPECT_TRUE(contains(e, path)) << e;
  EXPECT_TRUE(contains(e, "expected a string whose global heap object is intact")) << e;
  EXPECT_TRUE(contains(e, "past the collection's end")) << e;
}

}  // namespace test_string_heap
