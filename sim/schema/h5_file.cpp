// HDF5 C API behind the std-only interface of h5_file.hpp. Every HDF5 call that can fail
// goes through a check that turns a negative return into a jam::IoError carrying the
// innermost message of HDF5's error stack (its automatic printing is off).
#include "sim/schema/h5_file.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <numeric>
#include <optional>
#include <system_error>
#include <unordered_set>
#include <utility>

#include "sim/schema/h5_chunk_filters.hpp"
#include "sim/schema/h5_string_heap.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::h5 {
namespace {

// ------------------------------------------------------------------ HDF5 plumbing

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Hid() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// HDF5 prints its whole error stack to stderr by default; our errors say it better.
// The setting is the library's (per thread), so it is applied on every entry point
// rather than once at start-up.
//
// Before the library's first use it is also told not to close files itself at exit: a
// file whose close failed (a full disk) stays half-open in libhdf5 1.10, and closing it
// again from the exit handler crashes. Every File closes its own handles anyway.
void silence_hdf5() {
  static const bool no_atexit = [] { return H5dont_atexit() >= 0; }();
  (void)no_atexit;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

herr_t collect_error(unsigned, const H5E_error2_t* err, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (err != nullptr && err->desc != nullptr && err->desc[0] != '\0') out->emplace_back(err->desc);
  return 0;
}

// The innermost description on HDF5's error stack (the most specific one: "truncated
// file: eof = ...", "unable to lock file ..."), then the stack is cleared.
std::string hdf5_detail() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &messages);
  H5Eclear2(H5E_DEFAULT);
  if (messages.empty()) return "HDF5 error";
  const std::string& m = messages.back();
  // A failed write's message spans lines (time, buffer address, byte counts); the system's
  // reason is what a reader can act on.
  const std::string key = "error message = '";
  if (const auto at = m.find(key); at != std::string::npos) {
    const auto end = m.find('\'', at + key.size());
    const auto head = m.find(':');
    return "HDF5: " + m.substr(0, head) + ": " + m.substr(at + key.size(), end - at - key.size());
  }
  return "HDF5: " + m;
}

std::size_t product(const Shape& s) {
  return std::accumulate(s.begin(), s.end(), std::size_t{1}, std::multiplies<>());
}

std::vector<hsize_t> to_hsize(const Shape& s) { return {s.begin(), s.end()}; }

hid_t file_type(Type t) {
  switch (t) {
    case Type::float64:
      return H5T_IEEE_F64LE;
    case Type::float32:
      return H5T_IEEE_F32LE;
    case Type::int64:
      return H5T_STD_I64LE;
    case Type::int32:
      return H5T_STD_I32LE;
    default:
      return -1;
  }
}

hid_t memory_type(Type t) {
  switch (t) {
    case Type::float64:
      return H5T_NATIVE_DOUBLE;
    case Type::float32:
      return H5T_NATIVE_FLOAT;
    case Type::int64:
      return H5T_NATIVE_INT64;
    case Type::int32:
      return H5T_NATIVE_INT32;
    default:
      return -1;
  }
}

std::size_t element_size(Type t) { return (t == Type::float64 || t == Type::int64) ? 8 : 4; }

Type classify(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  if (cls == H5T_FLOAT)
    return size == 8 ? Type::float64 : size == 4 ? Type::float32 : Type::other_float;
  if (cls == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
    if (is_signed && size == 8) return Type::int64;
    if (is_signed && size == 4) return Type::int32;
    return Type::other_integer;
  }
  if (cls == H5T_STRING) return Type::string;
  return Type::other;
}

bool is_integer(Type t) { return t == Type::int64 || t == Type::int32 || t == Type::other_integer; }
bool is_float(Type t) { return t == Type::float64 || t == Type::float32 || t == Type::other_float; }

// Chunk of an extendible dataset. Why these sizes: a chunk is the unit HDF5 compresses
// and reads, so it should be big enough for deflate to work (tens of KiB and more) and
// small enough that reading one frame does not inflate much more than that frame; the
// default chunk cache we set (8 MiB) must hold a few of them.
Shape chunk_for(const Shape& row, std::size_t elem_bytes, std::size_t chunk_rows) {
  constexpr std::size_t target_bytes = 256 * 1024;
  constexpr std::size_t max_chunk_bytes = 1024 * 1024;
  constexpr std::size_t max_rows = 8192;
  Shape chunk(row.size() + 1);
  std::copy(row.begin(), row.end(), chunk.begin() + 1);
  const std::size_t row_bytes = std::max<std::size_t>(1, product(row) * elem_bytes);
  if (chunk_rows > 0) {
    chunk[0] = chunk_rows;
  } else if (row_bytes > max_chunk_bytes && !row.empty()) {
    // One frame of a large system: one row per chunk, split along the slot dimension.
    chunk[0] = 1;
    const std::size_t bytes_per_slot = row_bytes / row[0];
    chunk[1] = std::clamp<std::size_t>(max_chunk_bytes / std::max<std::size_t>(1, bytes_per_slot),
                                       1, row[0]);
  } else {
    chunk[0] = std::clamp<std::size_t>(target_bytes / row_bytes, 1, max_rows);
  }
  return chunk;
}

Hid chunked_compressed_dcpl(const Shape& chunk, const std::string& file, const std::string& path) {
  Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  const auto dims = to_hsize(chunk);
  if (!dcpl.valid() || H5Pset_chunk(dcpl.get(), static_cast<int>(dims.size()), dims.data()) < 0 ||
      H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), 4) < 0) {
    schema::throw_io_error(file, path,
                           "a chunked, compressed dataset (chunk " + shape_text(chunk) + ")",
                           hdf5_detail());
  }
  return dcpl;
}

// Link creation that makes missing parent groups, so writers need not create them first.
Hid intermediate_lcpl() {
  Hid lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

herr_t collect_link(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t i = 0;
  while (i < path.size()) {
    while (i < path.size() && path[i] == '/') ++i;
    std::size_t j = i;
    while (j < path.size() && path[j] != '/') ++j;
    if (j > i) parts.push_back(path.substr(i, j - i));
    i = j;
  }
  return parts;
}

std::string attribute_label(const std::string& object, const std::string& name) {
  return object + " attr " + name;
}

}  // namespace

const char* type_name(Type type) {
  switch (type) {
    case Type::float64:
      return "float64";
    case Type::float32:
      return "float32";
    case Type::int64:
      return "int64";
    case Type::int32:
      return "int32";
    case Type::other_integer:
      return "integer (not int32/int64)";
    case Type::other_float:
      return "float (not float32/float64)";
    case Type::string:
      return "string";
    case Type::other:
      return "a non-numeric type";
  }
  return "?";
}

std::string shape_text(const Shape& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

bool is_hdf5(const std::string& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  const htri_t r = H5Fis_hdf5(path.c_str());
  H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

// The room reserve_after_end() left past the end, given back: the end is what the closed
// file's superblock says, read back by a fresh open (a missing or damaged file is left be).
void trim_to_end(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) {
    H5Eclear2(H5E_DEFAULT);
    return;
  }
  haddr_t eoa = 0;
  const bool known = H5Fget_eoa(file, &eoa) >= 0;
  H5Fclose(file);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (known && !ec && size > eoa) std::filesystem::resize_file(path, eoa, ec);
}

// ------------------------------------------------------------------ File::Impl

struct File::Impl {
  std::string path;
  bool writable = false;
  hid_t file = -1;
  // Datasets stay open between calls so their chunk caches survive: appending frame after
  // frame, or reading contact frame after frame, then touches each chunk once.
  std::map<std::string, hid_t> datasets;
  bool reserved = false;  // reserve_after_end() ran: close() gives back what was not used
  // Chunks (by address) whose filtered size was checked, and the descriptor that reads
  // their stored bytes: each chunk is inflated once more, the first time a read touches it.
  mutable std::unordered_set<haddr_t> verified_chunks;
  mutable int raw_fd = -1;
  mutable std::optional<hsize_t> base;  // base_address(), once asked

  ~Impl() { close_all(false); }

  [[noreturn]] void fail(const std::string& object, const std::string& expected,
                         const std::string& got) const {
    schema::throw_io_error(path, object, expected, got);
  }
  [[noreturn]] void fail_hdf5(const std::string& object, const std::string& expected) const {
    schema::throw_io_error(path, object, expected, hdf5_detail());
  }

  // The file offset of address 0: HDF5 addresses count from the end of the user block.
  hsize_t base_address() const {
    if (!base) {
      hsize_t userblock = 0;
      Hid fcpl(H5Fget_create_plist(file), H5Pclose);
      if (!fcpl.valid() || H5Pget_userblock(fcpl.get(), &userblock) < 0)
        fail_hdf5("/", "a file whose superblock gives its user block");
      base = userblock;
    }
    return *base;
  }

  // A chunk's bytes as stored, from file offset `offset` (its address and size already
  // checked to lie in the file).
  std::vector<unsigned char> stored_bytes(hsize_t offset, hsize_t bytes, const std::string& object) const {
    if (raw_fd < 0) raw_fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    std::vector<unsigned char> out(static_cast<std::size_t>(bytes));
    std::size_t got = 0;
    while (raw_fd >= 0 && got < out.size()) {
      const ssize_t n = ::pread(raw_fd, out.data() + got, out.size() - got, static_cast<off_t>(offset + got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (got != out.size())
      fail(object, "a chunk of " + std::to_string(bytes) + " bytes readable at byte " + std::to_string(offset),
           raw_fd < 0 ? std::string("a file that cannot be opened again: ") + std::strerror(errno)
                      : std::to_string(got) + " bytes");
    return out;
  }

  void require_writable(const std::string& object) const {
    if (!writable) fail(object, "a file opened for writing", "a file opened read-only");
  }

  void require_absolute(const std::string& object) const {
    if (object.empty() || object[0] != '/')
      fail(object, "an absolute object path", "'" + object + "'");
  }

  bool exists(const std::string& object) const {
    require_absolute(object);
    const auto parts = split_path(object);
    if (parts.empty()) return true;
    std::string canonical;
    for (const auto& part : parts) canonical += "/" + part;
    // One lookup of the whole path: libhdf5 fails it when a parent is missing or is not a
    // group, which is "does not exist" as much as a missing last link (checking each
    // parent in turn walked the path once per level).
    if (H5Lexists(file, canonical.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    const htri_t r = H5Oexists_by_name(file, canonical.c_str(), H5P_DEFAULT);  // dangling links
    H5Eclear2(H5E_DEFAULT);
    return r > 0;
  }

  // The object's header is read, not the object opened: opening a dataset copies its
  // property lists and sets up a chunk cache, which made the schema check's many kind()
  // calls the costliest part of opening a dump.
  H5I_type_t kind(const std::string& object) const {
    if (!exists(object)) return H5I_BADID;
#if H5_VERSION_GE(1, 12, 0)
    H5O_info2_t info;
    const herr_t r = H5Oget_info_by_name3(file, object.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT);
#else
    H5O_info_t info;
    const herr_t r = H5Oget_info_by_name2(file, object.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT);
#endif
    if (r < 0) fail_hdf5(object, "an intact object");
    switch (info.type) {
      case H5O_TYPE_GROUP: return H5I_GROUP;
      case H5O_TYPE_DATASET: return H5I_DATASET;
      case H5O_TYPE_NAMED_DATATYPE: return H5I_DATATYPE;
      default: fail_hdf5(object, "a group, a dataset or a named datatype");
    }
  }

  Hid open_object(const std::string& object) const {
    if (!exists(object)) fail(object, "an existing group or dataset", "no such object");
    Hid o(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.valid()) fail_hdf5(object, "an intact group or dataset");
    return o;
  }

  hid_t dataset(const std::string& path_in) {
    const auto it = datasets.find(path_in);
    if (it != datasets.end()) return it->second;
    const H5I_type_t k = kind(path_in);
    if (k == H5I_BADID) fail(path_in, "an existing dataset", "no such object");
    if (k != H5I_DATASET) fail(path_in, "a dataset", "a group");
    // A chunk cache that holds a few of our largest chunks (see chunk_for).
    Hid dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
    H5Pset_chunk_cache(dapl.get(), 1021, 8 * 1024 * 1024, 0.75);
    const hid_t d = H5Dopen2(file, path_in.c_str(), dapl.get());
    if (d < 0) fail_hdf5(path_in, "an intact dataset");
    datasets.emplace(path_in, d);
    return d;
  }

  Shape shape_of(hid_t d, const std::string& path_in) const {
    Hid space(H5Dget_space(d), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail_hdf5(path_in, "a simple dataspace");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0) {
      fail_hdf5(path_in, "a simple dataspace");
    }
    return {dims.begin(), dims.end()};
  }

  Type type_of_dataset(hid_t d, const std::string& path_in) const {
    Hid t(H5Dget_type(d), H5Tclose);
    if (!t.valid()) fail_hdf5(path_in, "a dataset with a type");
    return classify(t.get());
  }

  // What a damaged or hostile header could make libhdf5 (or us) allocate, checked before
  // it does: a dataset cannot hold more than its storage decompresses to (deflate: at most
  // about 1032 times), and no chunk it reads can be larger than the file or end past it.
  void check_storage(hid_t d, const std::string& path_in, const Shape& dims, bool whole, std::size_t first,
                     std::size_t count) const {
    Hid type(H5Dget_type(d), H5Tclose);
    const double element = type.valid() ? static_cast<double>(H5Tget_size(type.get())) : 8.0;
    const double logical = static_cast<double>(product(dims)) * element;
    const double stored = static_cast<double>(H5Dget_storage_size(d));
    if (logical > 1100.0 * stored + 1048576.0) {
      fail(path_in, "a dataset whose elements are stored in the file",
           shape_text(dims) + " (" + std::to_string(static_cast<long long>(logical)) + " bytes) in " +
               std::to_string(static_cast<long long>(stored)) + " bytes of storage (rows never written, or a damaged header)");
    }
    Hid dcpl(H5Dget_create_plist(d), H5Pclose);
    if (!dcpl.valid() || H5Pget_layout(dcpl.get()) != H5D_CHUNKED || dims.empty()) return;
    std::vector<hsize_t> chunk(dims.size());
    if (H5Pget_chunk(dcpl.get(), static_cast<int>(dims.size()), chunk.data()) != static_cast<int>(dims.size())) return;
    hsize_t file_bytes = 0;
    if (H5Fget_filesize(file, &file_bytes) < 0) return;
    // A chunk whose filters were skipped (a bit of its mask per filter) is stored raw, so it
    // must hold a whole chunk: libhdf5 1.10 copies a whole chunk out of whatever it stored,
    // and a damaged mask on a compressed chunk read past its buffer (test_dump_reader's
    // CorruptedBytesAreIoErrorsNotCrashes, under ASan).
    const int filters = H5Pget_nfilters(dcpl.get());
    const unsigned all_filters = filters <= 0 ? 0u : filters >= 32 ? ~0u : (1u << filters) - 1u;
    std::vector<int> pipeline;
    for (int k = 0; k < filters; ++k) {
      unsigned flags = 0, config = 0;
      std::size_t nvalues = 0;
      pipeline.push_back(static_cast<int>(H5Pget_filter2(dcpl.get(), static_cast<unsigned>(k), &flags, &nvalues,
                                                         nullptr, 0, nullptr, &config)));
    }
    // A file this process writes keeps its newest chunks in libhdf5's cache, not yet on
    // disk: their filtered size is checked only in files opened for reading.
    const bool check_filtered = !writable && filters > 0;
    hsize_t chunk_bytes = static_cast<hsize_t>(element);
    for (const hsize_t c : chunk) chunk_bytes *= c;
    // The chunks the selection touches, in row-major order of their grid positions.
    std::vector<hsize_t> lo(dims.size()), hi(dims.size());
    for (std::size_t k = 0; k < dims.size(); ++k) {
      const hsize_t begin = (k == 0 && !whole) ? first : 0, end = (k == 0 && !whole) ? first + count : dims[k];
      if (end == 0 || chunk[k] == 0) return;
      lo[k] = begin / chunk[k];
      hi[k] = (end - 1) / chunk[k];
    }
    std::vector<hsize_t> at = lo, offset(dims.size());
    while (true) {
      for (std::size_t k = 0; k < dims.size(); ++k) offset[k] = at[k] * chunk[k];
      unsigned mask = 0;
      haddr_t addr = HADDR_UNDEF;
      hsize_t bytes = 0;
      if (H5Dget_chunk_info_by_coord(d, offset.data(), &mask, &addr, &bytes) >= 0 && addr != HADDR_UNDEF) {
        if (bytes > file_bytes || addr > file_bytes - bytes || base_address() > file_bytes - bytes - addr)
          fail(path_in, "chunks inside the file (" + std::to_string(file_bytes) + " bytes)",
               "a chunk of " + std::to_string(bytes) + " bytes at byte " + std::to_string(addr) + " (a damaged chunk index)");
        if ((mask & ~all_filters) != 0)
          fail(path_in, "chunks whose filter mask names the dataset's " + std::to_string(filters < 0 ? 0 : filters) +
                            " filter(s)",
               "mask " + std::to_string(mask) + " (a damaged chunk index)");
        if ((mask & all_filters) == all_filters && bytes != chunk_bytes)
          fail(path_in, "an unfiltered chunk of " + std::to_string(chunk_bytes) + " bytes",
               std::to_string(bytes) + " bytes (a damaged chunk index)");
        if (check_filtered && (mask & all_filters) != all_filters && verified_chunks.count(addr) == 0) {
          const std::string problem =
              filtered_chunk_problem(stored_bytes(base_address() + addr, bytes, path_in), pipeline, mask, chunk_bytes);
          if (!problem.empty())
            fail(path_in, "chunks that decompress to " + std::to_string(chunk_bytes) + " bytes",
                 problem + " at address " + std::to_string(addr) + " (a damaged chunk)");
          verified_chunks.insert(addr);  // only once it passed: a refused chunk stays refused
        }
      }
      H5Eclear2(H5E_DEFAULT);
      std::size_t k = dims.size();
      while (k > 0 && at[k - 1] == hi[k - 1]) {
        at[k - 1] = lo[k - 1];
        --k;
      }
      if (k == 0) break;
      ++at[k - 1];
    }
  }

  // Reads all of a dataset, or rows [first, first+count) of its first dimension.
  void read(const std::string& path_in, hid_t memtype, void* out, std::size_t n_expected,
            bool whole, std::size_t first, std::size_t count, const Shape& dims) {
    const hid_t d = dataset(path_in);
    if (n_expected == 0) return;
    if (whole) {
      if (H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
        fail_hdf5(path_in, "a readable dataset of shape " + shape_text(dims));
      }
      return;
    }
    Hid fspace(H5Dget_space(d), H5Sclose);
    std::vector<hsize_t> start(dims.size(), 0), cnt = to_hsize(dims);
    start[0] = first;
    cnt[0] = count;
    const hsize_t n = n_expected;
    Hid mspace(H5Screate_simple(1, &n, nullptr), H5Sclose);
    if (H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, cnt.data(),
                            nullptr) < 0 ||
        H5Dread(d, memtype, mspace.get(), fspace.get(), H5P_DEFAULT, out) < 0) {
      fail_hdf5(path_in, "readable rows " + std::to_string(first) + ".." +
                             std::to_string(first + count - 1) + " of shape " + shape_text(dims));
    }
  }

  template <class T>
  std::vector<T> read_rows(const std::string& path_in, hid_t memtype, bool ints, bool whole,
                           std::size_t first, std::size_t count) {
    const hid_t d = dataset(path_in);
    const Shape dims = shape_of(d, path_in);
    const Type t = type_of_dataset(d, path_in);
    if (ints ? !is_integer(t) : !(is_integer(t) || is_float(t))) {
      fail(path_in, ints ? "an integer dataset" : "a numeric dataset", type_name(t));
    }
    std::size_t n = product(dims);
    if (!whole) {
      if (dims.empty()) fail(path_in, "a dataset with rows", "a scalar");
      if (first > dims[0] || count > dims[0] - first) {
        fail(path_in,
             "rows within 0.." + std::to_string(dims[0]) + " (shape " + shape_text(dims) + ")",
             "rows " + std::to_string(first) + ".." + std::to_string(first + count));
      }
      n = (dims[0] == 0 ? 0 : n / dims[0]) * count;
    }
    if (n > 0) check_storage(d, path_in, dims, whole, first, count);  // before the allocation below
    std::vector<T> out(n);
    read(path_in, memtype, out.data(), n, whole, first, count, dims);
    return out;
  }

  std::size_t append(const std::string& path_in, const void* data, std::size_t n, Type mem) {
    require_writable(path_in);
    const hid_t d = dataset(path_in);
    Hid space(H5Dget_space(d), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1) fail(path_in, "an extendible dataset", "a scalar dataset");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), maxdims(dims.size());
    H5Sget_simple_extent_dims(space.get(), dims.data(), maxdims.data());
    if (maxdims[0] != H5S_UNLIMITED) fail(path_in, "an extendible dataset", "a fixed-size dataset");
    const Type stored = type_of_dataset(d, path_in);
    if (is_integer(stored) && !is_integer(mem)) {
      fail(path_in, std::string("integer data for a ") + type_name(stored) + " dataset",
           type_name(mem));
    }
    std::size_t row = 1;
    for (std::size_t i = 1; i < dims.size(); ++i) row *= dims[i];
    if (n == 0 || n % row != 0) {
      fail(path_in, "a positive multiple of the row size " + std::to_string(row) + " values",
           std::to_string(n) + " values");
    }
    const hsize_t rows = n / row;
    std::vector<hsize_t> grown = dims, start(dims.size(), 0), count = dims;
    grown[0] += rows;
    start[0] = dims[0];
    count[0] = rows;
    if (H5Dset_extent(d, grown.data()) < 0) fail_hdf5(path_in, "a dataset that can grow");
    Hid fspace(H5Dget_space(d), H5Sclose);
    const hsize_t nn = n;
    Hid mspace(H5Screate_simple(1, &nn, nullptr), H5Sclose);
    if (H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr) < 0 ||
        H5Dwrite(d, memory_type(mem), mspace.get(), fspace.get(), H5P_DEFAULT, data) < 0) {
      fail_hdf5(path_in, "a writable dataset");
    }
    return static_cast<std::size_t>(grown[0]);
  }

  void write_fixed(const std::string& path_in, const Shape& shape, const void* data, std::size_t n,
                   Type type) {
    require_writable(path_in);
    require_absolute(path_in);
    if (product(shape) != n) {
      fail(path_in,
           "data of " + std::to_string(product(shape)) + " values for shape " + shape_text(shape),
           std::to_string(n) + " values");
    }
    if (exists(path_in)) fail(path_in, "a new dataset", "an existing object");
    const auto dims = to_hsize(shape);
    Hid space(shape.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
              H5Sclose);
    Hid dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    const bool big =
        n >= 65536 && std::all_of(shape.begin(), shape.end(), [](std::size_t s) { return s > 0; });
    if (big) {
      // A fixed dimension may not be smaller than its chunk.
      Shape chunk = chunk_for(Shape(shape.begin() + 1, shape.end()), element_size(type), 0);
      chunk[0] = std::min(chunk[0], shape[0]);
      dcpl = chunked_compressed_dcpl(chunk, path, path_in);
    }
    Hid lcpl = intermediate_lcpl();
    Hid d(H5Dcreate2(file, path_in.c_str(), file_type(type), space.get(), lcpl.get(), dcpl.get(),
                     H5P_DEFAULT),
          H5Dclose);
    if (!d.valid()) fail_hdf5(path_in, "a new dataset of shape " + shape_text(shape));
    if (n > 0 && H5Dwrite(d.get(), memory_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      fail_hdf5(path_in, "a writable dataset");
    }
  }

  // ---- attributes

  Hid open_attribute(const std::string& object, const std::string& name, Hid& obj) const {
    obj = open_object(object);
    const htri_t has = H5Aexists(obj.get(), name.c_str());
    if (has < 0) fail_hdf5(attribute_label(object, name), "an attribute");
    if (has == 0) fail(attribute_label(object, name), "an existing attribute", "no such attribute");
    Hid a(H5Aopen(obj.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!a.valid()) fail_hdf5(attribute_label(object, name), "an intact attribute");
    return a;
  }

  void write_attribute(const std::string& object, const std::string& name, hid_t ftype, hid_t mtype,
                       const std::vector<hsize_t>& dims, const void* data) {
    require_writable(attribute_label(object, name));
    Hid obj = open_object(object);
    if (H5Aexists(obj.get(), name.c_str()) > 0 && H5Adelete(obj.get(), name.c_str()) < 0) {
      fail_hdf5(attribute_label(object, name), "a replaceable attribute");
    }
    Hid space(dims.empty() ? H5Screate(H5S_SCALAR)
                           : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
              H5Sclose);
    Hid a(H5Acreate2(obj.get(), name.c_str(), ftype, space.get(), H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose);
    if (!a.valid() || H5Awrite(a.get(), mtype, data) < 0) {
      fail_hdf5(attribute_label(object, name), "a writable attribute");
    }
  }

  // Variable-length UTF-8, as h5py writes strings: h5py then reads them back as str (a
  // fixed-length string comes back as bytes, and MDAnalysis stops at the time unit b's'). Their text
  // lives in a global heap, which read_strings checks before libhdf5 reads it.
  void write_strings(const std::string& object, const std::string& name,
                     const std::vector<std::string>& values, bool scalar) {
    Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(t.get(), H5T_VARIABLE);
    H5Tset_cset(t.get(), H5T_CSET_UTF8);
    std::vector<const char*> ptrs;
    ptrs.reserve(values.size());
    for (const auto& v : values) ptrs.push_back(v.c_str());
    const std::vector<hsize_t> dims =
        scalar ? std::vector<hsize_t>{} : std::vector<hsize_t>{values.size()};
    write_attribute(object, name, t.get(), t.get(), dims, ptrs.data());
  }

  // Every heap reference of a variable-length string attribute, checked against the
  // collection it names as libhdf5 1.10 would decode it (h5_string_heap.hpp): a damaged
  // heap or reference is an IoError here instead of a crash inside H5Aread.
  void check_string_heap(hid_t attribute, std::size_t count, const std::string& label) const {
    Hid fcpl(H5Fget_create_plist(file), H5Pclose);
    HeapLayout layout;
    if (!fcpl.valid() || H5Pget_sizes(fcpl.get(), &layout.sizeof_address, &layout.sizeof_length) < 0)
      fail_hdf5(label, "a file whose superblock gives its address sizes");
    layout.base_address = base_address();
    // A file open for writing may hold the heap in libhdf5's cache only.
    if (writable && H5Fflush(file, H5F_SCOPE_LOCAL) < 0) fail_hdf5(label, "a file that flushes");
    hsize_t file_bytes = 0;
    if (H5Fget_filesize(file, &file_bytes) < 0) fail_hdf5(label, "a file of known size");
    std::vector<HeapReference> refs;
    std::string why;
    if (!read_heap_references(attribute, count, layout, refs, why))
      fail(label, "a variable-length string attribute with readable heap references", why + "; " + hdf5_detail());
    for (const auto& ref : refs) {
      const std::string problem = heap_reference_problem(path, file_bytes, layout, ref);
      if (!problem.empty())
        fail(label, "a string whose global heap object is intact", problem + " (a damaged file)");
    }
  }

  std::vector<std::string> read_strings(const std::string& object, const std::string& name) const {
    Hid obj;
    Hid a = open_attribute(object, name, obj);
    const std::string label = attribute_label(object, name);
    Hid t(H5Aget_type(a.get()), H5Tclose);
    const Type kind_of = classify(t.get());
    if (kind_of != Type::string)
      fail(label, "a string attribute", std::string("a ") + type_name(kind_of) + " attribute");
    Hid space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t np = H5Sget_simple_extent_npoints(space.get());
    if (np < 0) fail_hdf5(label, "a readable attribute");
    const auto n = static_cast<std::size_t>(np);
    std::vector<std::string> out;
    out.reserve(n);
    if (H5Tis_variable_str(t.get()) > 0) {
      check_string_heap(a.get(), n, label);
      Hid mt(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mt.get(), H5T_VARIABLE);
      H5Tset_cset(mt.get(), H5Tget_cset(t.get()));
      std::vector<char*> ptrs(n, nullptr);
      if (H5Aread(a.get(), mt.get(), ptrs.data()) < 0)
        fail_hdf5(label, "a readable string attribute");
      for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
      H5Dvlen_reclaim(mt.get(), space.get(), H5P_DEFAULT, ptrs.data());
      return out;
    }
    const std::size_t width = H5Tget_size(t.get());
    const H5T_str_t pad = H5Tget_strpad(t.get());
    std::vector<char> buf(width * n + 1, '\0');
    if (H5Aread(a.get(), t.get(), buf.data()) < 0) fail_hdf5(label, "a readable string attribute");
    for (std::size_t i = 0; i < n; ++i) {
      const char* s = buf.data() + i * width;
      std::size_t len = 0;
      while (len < width && s[len] != '\0') ++len;
      if (pad == H5T_STR_SPACEPAD) {
        while (len > 0 && s[len - 1] == ' ') --len;
      }
      out.emplace_back(s, len);
    }
    return out;
  }

  template <class T>
  std::vector<T> read_numbers(const std::string& object, const std::string& name, hid_t memtype,
                              bool ints) const {
    Hid obj;
    Hid a = open_attribute(object, name, obj);
    const std::string label = attribute_label(object, name);
    Hid t(H5Aget_type(a.get()), H5Tclose);
    const Type kind_of = classify(t.get());
    if (ints ? !is_integer(kind_of) : !(is_integer(kind_of) || is_float(kind_of))) {
      fail(label, ints ? "an integer attribute" : "a numeric attribute",
           std::string("a ") + type_name(kind_of) + " attribute");
    }
    Hid space(H5Aget_space(a.get()), H5Sclose);
    const hssize_t np = H5Sget_simple_extent_npoints(space.get());
    if (np < 0) fail_hdf5(label, "a readable attribute");
    std::vector<T> out(static_cast<std::size_t>(np));
    if (np > 0 && H5Aread(a.get(), memtype, out.data()) < 0)
      fail_hdf5(label, "a readable attribute");
    return out;
  }

  bool close_all(bool report) {
    bool ok = true;
    if (raw_fd >= 0) ::close(raw_fd);
    raw_fd = -1;
    verified_chunks.clear();
    base.reset();
    for (auto& [name, d] : datasets) ok = H5Dclose(d) >= 0 && ok;
    datasets.clear();
    if (file >= 0) {
      ok = H5Fclose(file) >= 0 && ok;
      file = -1;
    }
    if (!ok && report) fail_hdf5("/", "a file that closes cleanly");
    if (!ok) H5Eclear2(H5E_DEFAULT);
    return ok;
  }
};

// ------------------------------------------------------------------ File

File::File(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
File::File(File&&) noexcept = default;
File& File::operator=(File&&) noexcept = default;
File::~File() = default;

File File::create(const std::string& path) {
  silence_hdf5();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->writable = true;
  // The 1.8 object format: attributes beyond 64 KiB (dense storage) and files that every
  // HDF5 since 1.8 reads. Not the 1.10 format: its superblock marks a file open for
  // writing, so the copy of a live file (or one left by a killed writer) would refuse to
  // open until h5clear is run on it.
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18);
  impl->file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (impl->file < 0) impl->fail_hdf5("/", "a new HDF5 file that can be written");
  return File(std::move(impl));
}

File File::open(const std::string& path, Mode mode) {
  silence_hdf5();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->writable = mode == Mode::read_write;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) impl->fail("/", "an existing HDF5 file", "no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    impl->fail("/", "an HDF5 file", "not a regular file");
  const auto bytes = std::filesystem::file_size(path, ec);
  const std::string size_text = std::to_string(ec ? 0 : bytes) + " bytes";
  if (!ec && bytes == 0) impl->fail("/", "an HDF5 file", "an empty file (0 bytes)");
  const htri_t signature = H5Fis_hdf5(path.c_str());
  if (signature == 0) {
    H5Eclear2(H5E_DEFAULT);
    impl->fail("/", "an HDF5 file", "a file without the HDF5 signature (" + size_text + ")");
  }
  if (signature < 0) impl->fail("/", "a readable HDF5 file", hdf5_detail());
  impl->file = H5Fopen(path.c_str(), impl->writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  if (impl->file < 0) {
    const std::string detail = hdf5_detail();
    if (detail.find("truncated") != std::string::npos) {
      impl->fail("/", "a complete HDF5 file",
                 "a truncated file (" + size_text + "; " + detail + ")");
    }
    if (detail.find("already open") != std::string::npos) {
      impl->fail(
          "/",
          std::string("a file this process does not already hold open in another mode (opening ") +
              (impl->writable ? "read-write" : "read-only") + ")",
          "a file already open (" + detail + ")");
    }
    if (detail.find("lock") != std::string::npos) {
      impl->fail("/", "a file no other process holds open for writing",
                 "a locked file (a writer may still be running; " + detail + ")");
    }
    impl->fail("/", "a readable HDF5 file",
               "a damaged or unreadable file (" + size_text + "; " + detail + ")");
  }
  return File(std::move(impl));
}

namespace {
File::Impl& live(const std::unique_ptr<File::Impl>& impl) {
  if (!impl || impl->file < 0) throw IoError("h5::File used after close() or a move");
  return *impl;
}
}  // namespace

const std::string& File::path() const { return live(impl_).path; }
bool File::writable() const { return live(impl_).writable; }

void File::flush() {
  auto& f = live(impl_);
  if (H5Fflush(f.file, H5F_SCOPE_GLOBAL) < 0)
    f.fail_hdf5("/", "a file that can be flushed to disk");
}

std::uint64_t File::reserve_after_end(std::uint64_t bytes) {
  auto& f = live(impl_);
  f.require_writable("/");
  haddr_t eoa = 0;
  void* handle = nullptr;
  if (H5Fget_eoa(f.file, &eoa) < 0 || H5Fget_vfd_handle(f.file, H5P_DEFAULT, &handle) < 0 || handle == nullptr)
    f.fail_hdf5("/", "a file whose end can be found");
  const int fd = *static_cast<int*>(handle);
  f.reserved = true;
  // posix_fallocate returns the error; EFBIG under ulimit -f, ENOSPC on a full disk.
  const int err = ::posix_fallocate(fd, static_cast<off_t>(eoa), static_cast<off_t>(bytes));
  if (err != 0 && err != EOPNOTSUPP && err != EINVAL) {
    f.fail("/", "room for " + std::to_string(bytes / 1024) + " KiB after its end (" + std::to_string(eoa) +
                    " bytes)",
           std::strerror(err));
  }
  return eoa;
}

void File::close() {
  if (!impl_) return;
  auto impl = std::move(impl_);
  if (impl->file >= 0 && impl->writable && H5Fflush(impl->file, H5F_SCOPE_GLOBAL) < 0) {
    impl->fail_hdf5("/", "a file that can be flushed to disk");
  }
  impl->close_all(true);
  if (impl->reserved) trim_to_end(impl->path);
}

bool File::exists(const std::string& object) const { return live(impl_).exists(object); }
bool File::is_group(const std::string& object) const {
  return live(impl_).kind(object) == H5I_GROUP;
}
bool File::is_dataset(const std::string& object) const {
  return live(impl_).kind(object) == H5I_DATASET;
}

std::vector<std::string> File::children(const std::string& group) const {
  auto& f = live(impl_);
  if (f.kind(group) != H5I_GROUP)
    f.fail(group, "a group", f.exists(group) ? "a dataset" : "no such object");
  Hid g(H5Gopen2(f.file, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) f.fail_hdf5(group, "an openable group");
  std::vector<std::string> names;
  hsize_t idx = 0;
  if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link, &names) < 0) {
    f.fail_hdf5(group, "a group whose links can be listed");
  }
  return names;
}

void File::create_group(const std::string& group) {
  auto& f = live(impl_);
  f.require_writable(group);
  f.require_absolute(group);
  if (f.exists(group)) {
    if (f.kind(group) != H5I_GROUP) f.fail(group, "a group", "a dataset");
    return;
  }
  Hid lcpl = intermediate_lcpl();
  Hid g(H5Gcreate2(f.file, group.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) f.fail_hdf5(group, "a new group");
}

void File::hard_link(const std::string& target, const std::string& link) {
  auto& f = live(impl_);
  f.require_writable(link);
  if (!f.exists(target)) f.fail(target, "an existing object to link to", "no such object");
  if (f.exists(link)) f.fail(link, "a new link", "an existing object");
  Hid lcpl = intermediate_lcpl();
  if (H5Lcreate_hard(f.file, target.c_str(), f.file, link.c_str(), lcpl.get(), H5P_DEFAULT) < 0) {
    f.fail_hdf5(link, "a new hard link to " + target);
  }
}

// ---- attributes

bool File::has_attribute(const std::string& object, const std::string& name) const {
  auto& f = live(impl_);
  if (!f.exists(object)) return false;
  Hid obj = f.open_object(object);
  const htri_t r = H5Aexists(obj.get(), name.c_str());
  if (r < 0) f.fail_hdf5(attribute_label(object, name), "an intact attribute");
  return r > 0;
}

std::vector<std::string> File::attribute_names(const std::string& object) const {
  auto& f = live(impl_);
  Hid obj = f.open_object(object);
  std::vector<std::string> names;
  hsize_t idx = 0;
  if (H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attribute, &names) < 0) {
    f.fail_hdf5(object, "an object whose attributes can be listed");
  }
  return names;
}

Type File::attribute_type(const std::string& object, const std::string& name) const {
  Hid obj;
  Hid a = live(impl_).open_attribute(object, name, obj);
  Hid t(H5Aget_type(a.get()), H5Tclose);
  return classify(t.get());
}

std::size_t File::attribute_size(const std::string& object, const std::string& name) const {
  auto& f = live(impl_);
  Hid obj;
  Hid a = f.open_attribute(object, name, obj);
  Hid space(H5Aget_space(a.get()), H5Sclose);
  const hssize_t np = H5Sget_simple_extent_npoints(space.get());
  if (np < 0) f.fail_hdf5(attribute_label(object, name), "a readable attribute");
  return static_cast<std::size_t>(np);
}

void File::write_string_attribute(const std::string& object, const std::string& name,
                                  const std::string& value) {
  live(impl_).write_strings(object, name, {value}, true);
}
void File::write_strings_attribute(const std::string& object, const std::string& name,
                                   const std::vector<std::string>& values) {
  live(impl_).write_strings(object, name, values, false);
}
void File::write_double_attribute(const std::string& object, const std::string& name,
                                  double value) {
  live(impl_).write_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}
void File::write_doubles_attribute(const std::string& object, const std::string& name,
                                   std::span<const double> values) {
  live(impl_).write_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()},
                              values.data());
}
void File::write_int_attribute(const std::string& object, const std::string& name,
                               std::int64_t value) {
  live(impl_).write_attribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value);
}
void File::write_ints_attribute(const std::string& object, const std::string& name,
                                std::span<const std::int64_t> values) {
  live(impl_).write_attribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {values.size()},
                              values.data());
}

namespace {
template <class T>
T only(const std::vector<T>& v, const File::Impl& f, const std::string& object,
       const std::string& name) {
  if (v.size() != 1)
    f.fail(attribute_label(object, name), "a single value", std::to_string(v.size()) + " values");
  return v[0];
}
}  // namespace

std::string File::read_string_attribute(const std::string& object, const std::string& name) const {
  auto& f = live(impl_);
  return only(f.read_strings(object, name), f, object, name);
}
std::vector<std::string> File::read_strings_attribute(const std::string& object,
                                                      const std::string& name) const {
  return live(impl_).read_strings(object, name);
}
double File::read_double_attribute(const std::string& object, const std::string& name) const {
  auto& f = live(impl_);
  return only(f.read_numbers<double>(object, name, H5T_NATIVE_DOUBLE, false), f, object, name);
}
std::vector<double> File::read_doubles_attribute(const std::string& object,
                                                 const std::string& name) const {
  return live(impl_).read_numbers<double>(object, name, H5T_NATIVE_DOUBLE, false);
}
std::int64_t File::read_int_attribute(const std::string& object, const std::string& name) const {
  auto& f = live(impl_);
  return only(f.read_numbers<std::int64_t>(object, name, H5T_NATIVE_INT64, true), f, object, name);
}
std::vector<std::int64_t> File::read_ints_attribute(const std::string& object,
                                                    const std::string& name) const {
  return live(impl_).read_numbers<std::int64_t>(object, name, H5T_NATIVE_INT64, true);
}

// ---- datasets

void File::write_dataset(const std::string& path, const Shape& shape,
                         std::span<const double> data) {
  live(impl_).write_fixed(path, shape, data.data(), data.size(), Type::float64);
}
void File::write_dataset(const std::string& path, const Shape& shape, std::span<const float> data) {
  live(impl_).write_fixed(path, shape, data.data(), data.size(), Type::float32);
}
void File::write_dataset(const std::string& path, const Shape& shape,
                         std::span<const std::int64_t> data) {
  live(impl_).write_fixed(path, shape, data.data(), data.size(), Type::int64);
}
void File::write_dataset(const std::string& path, const Shape& shape,
                         std::span<const std::int32_t> data) {
  live(impl_).write_fixed(path, shape, data.data(), data.size(), Type::int32);
}

void File::create_extendible(const std::string& path, Type type, const Shape& row_shape,
                             std::size_t chunk_rows) {
  auto& f = live(impl_);
  f.require_writable(path);
  f.require_absolute(path);
  if (file_type(type) < 0)
    f.fail(path, "a float64, float32, int64 or int32 dataset", type_name(type));
  if (std::any_of(row_shape.begin(), row_shape.end(), [](std::size_t s) { return s == 0; })) {
    f.fail(path, "row dimensions > 0", shape_text(row_shape));
  }
  if (f.exists(path)) f.fail(path, "a new dataset", "an existing object");
  std::vector<hsize_t> dims(row_shape.size() + 1, 0), maxdims(row_shape.size() + 1, 0);
  maxdims[0] = H5S_UNLIMITED;
  for (std::size_t i = 0; i < row_shape.size(); ++i) dims[i + 1] = maxdims[i + 1] = row_shape[i];
  Hid space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Hid dcpl =
      chunked_compressed_dcpl(chunk_for(row_shape, element_size(type), chunk_rows), f.path, path);
  Hid lcpl = intermediate_lcpl();
  Hid d(H5Dcreate2(f.file, path.c_str(), file_type(type), space.get(), lcpl.get(), dcpl.get(),
                   H5P_DEFAULT),
        H5Dclose);
  if (!d.valid()) f.fail_hdf5(path, "a new extendible dataset with rows " + shape_text(row_shape));
}

std::size_t File::append(const std::string& path, std::span<const double> rows) {
  return live(impl_).append(path, rows.data(), rows.size(), Type::float64);
}
std::size_t File::append(const std::string& path, std::span<const float> rows) {
  return live(impl_).append(path, rows.data(), rows.size(), Type::float32);
}
std::size_t File::append(const std::string& path, std::span<const std::int64_t> rows) {
  return live(impl_).append(path, rows.data(), rows.size(), Type::int64);
}
std::size_t File::append(const std::string& path, std::span<const std::int32_t> rows) {
  return live(impl_).append(path, rows.data(), rows.size(), Type::int32);
}

void File::truncate(const std::string& path, std::size_t rows) {
  auto& f = live(impl_);
  f.require_writable(path);
  const hid_t d = f.dataset(path);
  Hid space(H5Dget_space(d), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1) f.fail(path, "an extendible dataset", "a scalar dataset");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), maxdims(dims.size());
  H5Sget_simple_extent_dims(space.get(), dims.data(), maxdims.data());
  if (maxdims[0] != H5S_UNLIMITED) f.fail(path, "an extendible dataset", "a fixed-size dataset");
  if (rows > dims[0]) {
    f.fail(path, "at most " + std::to_string(dims[0]) + " rows to keep (truncate never grows)",
           std::to_string(rows) + " rows");
  }
  if (rows == dims[0]) return;
  dims[0] = rows;
  if (H5Dset_extent(d, dims.data()) < 0) f.fail_hdf5(path, "a dataset that can shrink");
}

Type File::dataset_type(const std::string& path) const {
  auto& f = live(impl_);
  return f.type_of_dataset(f.dataset(path), path);
}

Shape File::shape(const std::string& path) const {
  auto& f = live(impl_);
  return f.shape_of(f.dataset(path), path);
}

std::vector<double> File::read_doubles(const std::string& path) const {
  return live(impl_).read_rows<double>(path, H5T_NATIVE_DOUBLE, false, true, 0, 0);
}
std::vector<std::int64_t> File::read_ints(const std::string& path) const {
  return live(impl_).read_rows<std::int64_t>(path, H5T_NATIVE_INT64, true, true, 0, 0);
}
std::vector<double> File::read_doubles(const std::string& path, std::size_t first,
                                       std::size_t count) const {
  return live(impl_).read_rows<double>(path, H5T_NATIVE_DOUBLE, false, false, first, count);
}
std::vector<std::int64_t> File::read_ints(const std::string& path, std::size_t first,
                                          std::size_t count) const {
  return live(impl_).read_rows<std::int64_t>(path, H5T_NATIVE_INT64, true, false, first, count);
}

}  // namespace jam::h5
