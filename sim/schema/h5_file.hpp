#pragma once
// A thin RAII layer over the HDF5 C API, with no HDF5 type in sight: the solver's dump
// writer, the schema check and the analysis' reader speak std types only, and hdf5.h is
// compiled in h5_file.cpp alone.
//
// Objects are named by absolute paths ("/particles/grains/position/value"). Every failure,
// HDF5's or a misuse (wrong type, wrong size), is a jam::IoError that names the file, the
// object and what was expected; HDF5's own printing of its error stack is switched off.
//
// Storage choices (why, see docs/dump-format.md):
// - files use the HDF5 1.8 object format (readable by any HDF5 >= 1.8, h5py, h5md tools)
//   so attributes may exceed 64 KiB (the full config text lives in one);
// - extendible datasets are chunked along the growing first dimension, shuffled and
//   deflated (level 4); one append adds whole rows (frames);
// - numbers are stored little-endian; strings are fixed-length, NUL-terminated UTF-8.
//
// Not thread-safe (neither is the serial HDF5 build): one File per thread at most.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace jam::h5 {

enum class Mode { read_only, read_write };

// Element type of a dataset or attribute as stored in the file.
enum class Type { float64, float32, int64, int32, other_integer, other_float, string, other };
const char* type_name(Type type);

// Dimensions of a dataset, slowest first; empty for a scalar.
using Shape = std::vector<std::size_t>;
std::string shape_text(const Shape& shape);  // "[4, 100, 3]"

class File {
 public:
  // Creates (truncates) a file for writing.
  static File create(const std::string& path);
  // Opens an existing file. Fails with a clear IoError when the file is missing, is not
  // HDF5, is truncated, or is still locked by a writer.
  static File open(const std::string& path, Mode mode = Mode::read_only);

  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  ~File();  // closes quietly; call close() to see a failure

  const std::string& path() const;
  bool writable() const;

  // Writes every cached change to disk (H5Fflush): after it returns, a copy of the file,
  // or the file left by a writer killed later, holds everything written so far.
  void flush();
  // Allocates `bytes` of disk after the file's end (posix_fallocate), so the writes up to
  // the next flush cannot meet a full disk or a file-size limit halfway, where they would
  // leave metadata pointing past the end; throws IoError naming the cause when the room is
  // not there. Returns the end (bytes in use). Call right after flush(): nothing is then
  // pending, and a refusal leaves the file exactly as flushed.
  std::uint64_t reserve_after_end(std::uint64_t bytes);
  // Flushes and closes; the File is unusable afterwards.
  void close();

  // ------------------------------------------------------------ structure
  // True when every link on the path exists ("/" always does).
  bool exists(const std::string& object) const;
  bool is_group(const std::string& object) const;
  bool is_dataset(const std::string& object) const;
  // Names (not paths) of the links in a group, in name order.
  std::vector<std::string> children(const std::string& group) const;
  // Creates the group and any missing parents; an existing group is fine.
  void create_group(const std::string& group);
  // A second name for an existing object (H5MD shares step/time between elements this way).
  void hard_link(const std::string& target, const std::string& link);

  // ------------------------------------------------------------ attributes
  // On any group or dataset; writing replaces an attribute of the same name.
  bool has_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> attribute_names(const std::string& object) const;
  Type attribute_type(const std::string& object, const std::string& name) const;
  std::size_t attribute_size(const std::string& object, const std::string& name) const;

  void write_string_attribute(const std::string& object, const std::string& name,
                              const std::string& value);
  void write_strings_attribute(const std::string& object, const std::string& name,
                               const std::vector<std::string>& values);
  void write_double_attribute(const std::string& object, const std::string& name, double value);
  void write_doubles_attribute(const std::string& object, const std::string& name,
                               std::span<const double> values);
  void write_int_attribute(const std::string& object, const std::string& name, std::int64_t value);
  void write_ints_attribute(const std::string& object, const std::string& name,
                            std::span<const std::int64_t> values);

  // Reading checks the stored type: a number read as a string (or back) is an IoError; an
  // integer attribute may be read as double, not the reverse; a scalar reader wants one
  // element. Fixed- and variable-length strings are both accepted.
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::string> read_strings_attribute(const std::string& object,
                                                  const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  std::vector<double> read_doubles_attribute(const std::string& object,
                                             const std::string& name) const;
  std::int64_t read_int_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::int64_t> read_ints_attribute(const std::string& object,
                                                const std::string& name) const;

  // ------------------------------------------------------------ fixed datasets
  // data.size() must equal the product of shape; the stored type follows the data's type.
  // Large ones (>= 64 Ki elements) are chunked and compressed like extendible ones.
  void write_dataset(const std::string& path, const Shape& shape, std::span<const double> data);
  void write_dataset(const std::string& path, const Shape& shape, std::span<const float> data);
  void write_dataset(const std::string& path, const Shape& shape,
                     std::span<const std::int64_t> data);
  void write_dataset(const std::string& path, const Shape& shape,
                     std::span<const std::int32_t> data);

  // ------------------------------------------------------------ extendible datasets
  // An empty dataset of shape [0, row_shape...] that grows along its first dimension.
  // chunk_rows = 0 picks the chunk from the row size (about 256 KiB per chunk, at most 8192
  // rows; a row above 1 MiB is split along its second dimension).
  void create_extendible(const std::string& path, Type type, const Shape& row_shape,
                         std::size_t chunk_rows = 0);
  // Appends whole rows: data.size() must be a positive multiple of the row size. The data
  // are converted to the stored type (double into a float32 dataset, for instance).
  // Returns the new number of rows.
  std::size_t append(const std::string& path, std::span<const double> rows);
  std::size_t append(const std::string& path, std::span<const float> rows);
  std::size_t append(const std::string& path, std::span<const std::int64_t> rows);
  std::size_t append(const std::string& path, std::span<const std::int32_t> rows);
  // Shrinks an extendible dataset to its first `rows` rows (H5Dset_extent); the rows
  // beyond are gone. Used to roll a dump back to the frames a checkpoint knows, so a
  // resumed run appends where the checkpointed one stood. rows above the current count
  // is an IoError (this never grows a dataset).
  void truncate(const std::string& path, std::size_t rows);

  // ------------------------------------------------------------ reading
  Type dataset_type(const std::string& path) const;
  Shape shape(const std::string& path) const;
  // The whole dataset, row-major. Doubles may come from any numeric type; ints only from
  // an integer type.
  std::vector<double> read_doubles(const std::string& path) const;
  std::vector<std::int64_t> read_ints(const std::string& path) const;
  // Rows first .. first+count-1 of the first dimension (all of the others), row-major.
  std::vector<double> read_doubles(const std::string& path, std::size_t first,
                                   std::size_t count) const;
  std::vector<std::int64_t> read_ints(const std::string& path, std::size_t first,
                                      std::size_t count) const;

  struct Impl;

 private:
  explicit File(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// True when the file starts with an HDF5 signature (no exception for a missing file).
bool is_hdf5(const std::string& path);

}  // namespace jam::h5
