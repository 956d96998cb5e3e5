// Variable-length string attributes keep their text in a global heap collection ("GCOL")
// of the file; the attribute itself holds one reference per string (length, heap address,
// object index). libhdf5 1.10.8 trusts both: a damaged object size copies past the heap's
// buffer, an index beyond the heap reads past its object table, and a length shorter than
// the object overruns the string's buffer (each seen to crash or overrun on this machine).
// The HDF5 layer therefore reads the references raw and checks the collection they name
// before it lets libhdf5 read the strings. The parser is plain C++ (its tests need no
// hdf5.h); only read_heap_references calls libhdf5.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace jam::h5 {

struct HeapReference {
  std::uint32_t length = 0;   // bytes of the string (a string's base type is one byte)
  std::uint64_t address = 0;  // of the collection, relative to the file's base address; 0: empty
  std::uint32_t index = 0;    // of the object inside the collection
};

// How the file encodes heap references and collections (from its superblock).
struct HeapLayout {
  std::size_t sizeof_address = 8;
  std::size_t sizeof_length = 8;
  std::uint64_t base_address = 0;  // the user block's size: file offset of address 0
};

// The references of a variable-length string attribute, read by libhdf5 without reading
// the heap (a soft conversion to an opaque type of the reference's size). False, with
// `why` set, when libhdf5 cannot give them.
// `attribute` is an HDF5 attribute identifier (hid_t, a 64-bit integer in HDF5 1.10+).
bool read_heap_references(std::int64_t attribute, std::size_t count, const HeapLayout& layout,
                          std::vector<HeapReference>& out, std::string& why);

// Empty when libhdf5 1.10 can read `ref` safely from `collection` (the collection's bytes,
// from its signature on, as many as the file holds up to its declared size); otherwise what
// is wrong with it, in words. Parses the collection as libhdf5 does.
std::string heap_object_problem(const std::vector<unsigned char>& collection, const HeapLayout& layout,
                                const HeapReference& ref);

// Reads the collection `ref` names from the file at `path` (`file_bytes` long) and checks
// it with heap_object_problem. Empty when it is safe.
std::string heap_reference_problem(const std::string& path, std::uint64_t file_bytes, const HeapLayout& layout,
                                   const HeapReference& ref);

}  // namespace jam::h5
