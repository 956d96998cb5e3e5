#include "sim/schema/h5_string_heap.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <type_traits>

namespace jam::h5 {
namespace {

constexpr char kOpaqueTag[] = "jamscope: raw heap references";
// libhdf5 never makes a collection smaller (H5HG_MINSIZE) and reads that much first.
constexpr std::uint64_t kMinimumCollection = 4096;
// Collections grow to hold one large object; a string attribute's never need this much, and
// checking one must not allocate what a damaged size asks for.
constexpr std::uint64_t kLargestCollection = std::uint64_t{64} << 20;

std::uint64_t decode_le(const unsigned char* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = bytes; i > 0; --i) v = (v << 8) | p[i - 1];
  return v;
}

// A conversion from a variable-length string to an opaque type of the same size, as the
// identity on its bytes: the attribute's data as stored, which is its heap references.
// libhdf5 asks each soft conversion of the pair's classes whether it takes a pair; this one
// takes only its own tagged opaque type, so no other conversion changes.
herr_t raw_reference_conversion(hid_t src, hid_t dst, H5T_cdata_t* cdata, std::size_t, std::size_t,
                                std::size_t, void*, void*, hid_t) {
  if (cdata->command != H5T_CONV_INIT) return 0;
  if (H5Tis_variable_str(src) <= 0 || H5Tget_class(dst) != H5T_OPAQUE || H5Tget_size(src) != H5Tget_size(dst))
    return -1;
  char* tag = H5Tget_tag(dst);
  const bool ours = tag != nullptr && std::strcmp(tag, kOpaqueTag) == 0;
  H5free_memory(tag);
  return ours ? 0 : -1;
}

bool register_raw_reference_conversion() {
  const hid_t src = H5Tcopy(H5T_C_S1);
  const hid_t dst = H5Tcreate(H5T_OPAQUE, 1);
  const bool ok = src >= 0 && dst >= 0 && H5Tset_size(src, H5T_VARIABLE) >= 0 &&
                  H5Tregister(H5T_PERS_SOFT, "jamscope raw heap references", src, dst, raw_reference_conversion) >= 0;
  if (src >= 0) H5Tclose(src);
  if (dst >= 0) H5Tclose(dst);
  return ok;
}

}  // namespace

static_assert(std::is_same_v<hid_t, std::int64_t>, "read_heap_references takes hid_t as int64_t");

bool read_heap_references(std::int64_t attribute, std::size_t count, const HeapLayout& layout,
                          std::vector<HeapReference>& out, std::string& why) {
  out.clear();
  if (count == 0) return true;
  // Registered with the library once for the process: a conversion path is libhdf5's own
  // table, not ours to hold.
  static const bool registered = register_raw_reference_conversion();
  if (!registered) {
    why = "libhdf5 refused the raw-reference conversion";
    return false;
  }
  if (layout.sizeof_address == 0 || layout.sizeof_address > 8) {
    why = "heap addresses of " + std::to_string(layout.sizeof_address) + " bytes";
    return false;
  }
  const std::size_t size = 4 + layout.sizeof_address + 4;
  const hid_t memory = H5Tcreate(H5T_OPAQUE, size);
  if (memory < 0 || H5Tset_tag(memory, kOpaqueTag) < 0) {
    if (memory >= 0) H5Tclose(memory);
    why = "an opaque type for the references";
    return false;
  }
  std::vector<unsigned char> raw(count * size);
  const herr_t read = H5Aread(attribute, memory, raw.data());
  H5Tclose(memory);
  if (read < 0) {
    why = "references of " + std::to_string(size) + " bytes that libhdf5 could not read";
    return false;
  }
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = raw.data() + i * size;
    out[i].length = static_cast<std::uint32_t>(decode_le(p, 4));
    out[i].address = decode_le(p + 4, layout.sizeof_address);
    out[i].index = static_cast<std::uint32_t>(decode_le(p + 4 + layout.sizeof_address, 4));
  }
  return true;
}

std::string heap_object_problem(const std::vector<unsigned char>& collection, const HeapLayout& layout,
                                const HeapReference& ref) {
  if (ref.address == 0) return {};  // an empty string: libhdf5 reads no heap
  const std::string where = "the global heap collection at address " + std::to_string(ref.address);
  const std::size_t L = layout.sizeof_length;
  if (L == 0 || L > 8) return "lengths of " + std::to_string(L) + " bytes in the superblock";
  const std::size_t header = 4 + 1 + 3 + L;
  if (collection.size() < header) return where + " is cut short by the end of the file";
  if (std::memcmp(collection.data(), "GCOL", 4) != 0) return "no global heap collection (signature GCOL) at address " + std::to_string(ref.address);
  if (collection[4] != 1) return where + " has version " + std::to_string(collection[4]) + " (libhdf5 knows 1)";
  const std::uint64_t declared = decode_le(collection.data() + 8, L);
  if (declared < kMinimumCollection)
    return where + " declares " + std::to_string(declared) + " bytes (a collection holds at least 4096)";
  if (declared > kLargestCollection)
    return where + " declares " + std::to_string(declared) + " bytes (more than the 64 MiB a string attribute's collection may hold)";
  if (declared > collection.size())
    return where + " declares " + std::to_string(declared) + " bytes, past the end of the file";

  // The objects as libhdf5 1.10 decodes them: a header (index, references, reserved,
  // size) and the object padded to 8 bytes; index 0 is the free space, whose size counts
  // its header; a tail too short for a header is free space too. Any object that would run
  // past the collection's end (libhdf5 does not check) makes the collection unsafe.
  const std::size_t object_header = 2 + 2 + 4 + L;
  std::map<std::uint32_t, std::uint64_t> sizes;
  std::uint64_t p = header;
  while (p < declared) {
    const std::uint64_t left = declared - p;
    if (left < object_header) break;
    const auto index = static_cast<std::uint32_t>(decode_le(collection.data() + p, 2));
    const std::uint64_t size = decode_le(collection.data() + p + 8, L);
    std::uint64_t need = 0;
    if (index > 0) {
      if (size > left) return where + ": object " + std::to_string(index) + " declares " + std::to_string(size) +
                              " bytes, past the collection's end (" + std::to_string(declared) + " bytes)";
      need = object_header + ((size + 7) / 8) * 8;
    } else {
      need = size;
      if (need < object_header)
        return where + ": its free space declares " + std::to_string(size) + " bytes, less than its own header";
    }
    if (need > left)
      return where + ": object " + std::to_string(index) + " runs past the collection's end (" +
             std::to_string(declared) + " bytes)";
    sizes[index] = size;
    p += need;
  }
  if (ref.index == 0) return where + ": a string names object 0, the free space";
  const auto found = sizes.find(ref.index);
  if (found == sizes.end())
    return where + ": a string names object " + std::to_string(ref.index) + ", which the collection does not hold";
  if (found->second != ref.length)
    return where + ": object " + std::to_string(ref.index) + " holds " + std::to_string(found->second) +
           " bytes for a string of " + std::to_string(ref.length);
  return {};
}

std::string heap_reference_problem(const std::string& path, std::uint64_t file_bytes, const HeapLayout& layout,
                                   const HeapReference& ref) {
  if (ref.address == 0) return {};
  const std::uint64_t offset = layout.base_address + ref.address;
  if (offset < ref.address || offset >= file_bytes)
    return "a heap address " + std::to_string(ref.address) + " past the end of the file (" +
           std::to_string(file_bytes) + " bytes)";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "a file that can be opened again to check its global heap";
  const std::size_t header = 4 + 1 + 3 + (layout.sizeof_length <= 8 ? layout.sizeof_length : 0);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(std::min<std::uint64_t>(header, file_bytes - offset)));
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!in) return "the global heap collection at address " + std::to_string(ref.address) + ", which could not be read";
  if (bytes.size() == header && std::memcmp(bytes.data(), "GCOL", 4) == 0 && header > 8) {
    // Only as much as the file holds: a declared size past it is reported, not allocated.
    const std::uint64_t declared = decode_le(bytes.data() + 8, header - 8);
    const std::uint64_t available = std::min({declared, file_bytes - offset, kLargestCollection});
    if (available > bytes.size()) {
      const std::size_t had = bytes.size();
      bytes.resize(static_cast<std::size_t>(available));
      in.read(reinterpret_cast<char*>(bytes.data() + had), static_cast<std::streamsize>(available - had));
      if (!in) return "the global heap collection at address " + std::to_string(ref.address) + ", which could not be read";
    }
  }
  return heap_object_problem(bytes, layout, ref);
}

}  // namespace jam::h5
