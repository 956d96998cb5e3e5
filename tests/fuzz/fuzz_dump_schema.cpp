// Valid dumps, mutated where the schema checks look: the input picks a small synthetic
// dump (tests/support/synthetic_dump.hpp: its sizes, optional groups, float32 velocities
// and one of its deliberate breaks), overrides values before they are written (times,
// steps, ids, radii, positions, pair ids, forces, overlaps, parameters: NaN, Inf, huge,
// negative, out of order), then edits the written file through HDF5: attributes set to
// other strings and numbers (units, versions, names), datasets cut short, rewritten with
// another element type or shape, links and attributes deleted. The result is read as
// `analyse` reads it.
#include <hdf5.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "sim/schema/errors.hpp"
#include "sim/schema/h5_file.hpp"
#include "tests/support/synthetic_dump.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/read_whole_dump.hpp"

namespace td = jam::testdump;
namespace h5 = jam::h5;

namespace {

// Reads the input front to back; past its end every read gives zeros.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n, at = 0;
  bool more() const { return at < n; }
  std::uint8_t u8() { return at < n ? p[at++] : 0; }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | u8();
    return v;
  }
  double f64() {
    // Half the time a value the checks are about, else any bit pattern.
    static const double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                     -std::numeric_limits<double>::infinity(), 0.0, -1.0, 1e300, -1e-300, 5e-324};
    const std::uint8_t k = u8();
    if (k < 128) return special[k % 8];
    const std::uint64_t bits = u64();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  std::int64_t i64() {
    static const std::int64_t special[] = {-1, 0, 1, -2, std::numeric_limits<std::int64_t>::max(),
                                           std::numeric_limits<std::int64_t>::min(), 1000, 100};
    const std::uint8_t k = u8();
    return k < 128 ? special[k % 8] : static_cast<std::int64_t>(u64());
  }
  std::string text() {
    const std::size_t len = u8() % 24;
    std::string s;
    for (std::size_t i = 0; i < len; ++i) s += static_cast<char>(u8());
    return s;
  }
};

template <class T>
void poke(std::vector<T>& v, Bytes& b, T value) {
  if (!v.empty()) v[b.u64() % v.size()] = value;
}

void mutate_truth(td::Truth& t, Bytes& b) {
  switch (b.u8() % 16) {
    case 0: poke(t.particle_times, b, b.f64()); break;
    case 1: poke(t.particle_steps, b, b.i64()); break;
    case 2: if (!t.ids.empty()) poke(t.ids[b.u8() % t.ids.size()], b, b.i64()); break;
    case 3: if (!t.position.empty()) poke(t.position[b.u8() % t.position.size()], b, b.f64()); break;
    case 4: poke(t.radius, b, b.f64()); break;
    case 5: poke(t.species, b, static_cast<std::int32_t>(b.i64())); break;
    case 6: poke(t.contact_times, b, b.f64()); break;
    case 7: poke(t.contact_steps, b, b.i64()); break;
    case 8: poke(t.pair, b, b.i64()); break;
    case 9: poke(t.normal_force, b, b.f64()); break;
    case 10: poke(t.overlap, b, b.f64()); break;
    case 11: poke(t.sample_times, b, b.f64()); break;
    case 12: poke(t.base_force, b, b.f64()); break;
    case 13: poke(t.edges, b, b.f64()); break;
    case 14: poke(t.blade_position, b, b.f64()); break;
    default: if (!t.velocity.empty()) poke(t.velocity[b.u8() % t.velocity.size()], b, b.f64()); break;
  }
}

void list_objects(const h5::File& f, const std::string& group, std::vector<std::string>& out) {
  for (const std::string& c : f.children(group)) {
    const std::string p = (group == "/" ? "" : group) + "/" + c;
    out.push_back(p);
    if (f.is_group(p)) list_objects(f, p, out);
  }
}

// Deletes a link or an attribute with the C API (h5::File never deletes: the solver has no use for it).
void delete_in_file(const std::string& path, const std::string& object, const std::string& attribute) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) return;
  if (attribute.empty()) {
    H5Ldelete(file, object.c_str(), H5P_DEFAULT);
  } else {
    H5Adelete_by_name(file, object.c_str(), attribute.c_str(), H5P_DEFAULT);
  }
  H5Fclose(file);
}

void edit_file(const std::string& path, Bytes& b) {
  std::vector<std::string> objects{"/"};
  {
    const h5::File f = h5::File::open(path);
    list_objects(f, "/", objects);
  }
  for (int op = 0; op < 4 && b.more(); ++op) {
    const std::string object = objects[b.u8() % objects.size()];
    const std::uint8_t what = b.u8() % 8;
    if (what == 0) {
      delete_in_file(path, object, "");
      continue;
    }
    h5::File f = h5::File::open(path, h5::Mode::read_write);
    if (!f.exists(object)) continue;
    std::vector<std::string> attrs = f.attribute_names(object);
    static const char* names[] = {"unit", "version", "base_type", "gap_height", "time_step", "-1", "-2", "boundary"};
    const std::uint8_t pick = b.u8();
    const std::string attr = !attrs.empty() && pick < 192 ? attrs[pick % attrs.size()] : names[pick % 8];
    switch (what) {
      case 1: f.write_string_attribute(object, attr, b.text()); break;
      case 2: f.write_double_attribute(object, attr, b.f64()); break;
      case 3: f.write_int_attribute(object, attr, b.i64()); break;
      case 4: {
        const std::vector<std::int64_t> v{b.i64(), b.i64()};
        f.write_ints_attribute(object, attr, v);
        break;
      }
      case 5:
        f.close();
        if (!attrs.empty()) delete_in_file(path, object, attrs[pick % attrs.size()]);
        break;
      case 6:
        if (f.is_dataset(object)) {
          const h5::Shape s = f.shape(object);
          if (!s.empty() && s[0] > 0) f.truncate(object, b.u64() % s[0]);
        }
        break;
      default:
        // Rewritten with another element type and, now and then, another shape.
        if (f.is_dataset(object) && f.dataset_type(object) != h5::Type::string) {
          h5::Shape s = f.shape(object);
          const std::vector<double> v = f.read_doubles(object);
          f.close();
          delete_in_file(path, object, "");
          if (b.u8() % 2 == 0 && s.size() > 1) s = {v.size()};
          h5::File g = h5::File::open(path, h5::Mode::read_write);
          const std::uint8_t type = b.u8() % 3;
          if (type == 0) {
            std::vector<float> w(v.begin(), v.end());
            g.write_dataset(object, s, std::span<const float>(w));
          } else if (type == 1) {
            std::vector<std::int32_t> w;
            for (const double x : v) w.push_back(std::isfinite(x) && std::abs(x) < 2e9 ? static_cast<std::int32_t>(x) : 0);
            g.write_dataset(object, s, std::span<const std::int32_t>(w));
          } else {
            g.write_dataset(object, s, std::span<const double>(v));
          }
        }
        break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b{data, size};
  td::Options o;
  o.slots = 1 + b.u8() % 12;
  o.particle_frames = 1 + b.u8() % 5;
  o.contact_frames = 1 + b.u8() % 6;
  o.contacts_per_frame = b.u8() % 8;
  o.samples = b.u8() % 48;
  const std::uint8_t flags = b.u8();
  o.contacts = (flags & 1) == 0;
  o.timeseries = (flags & 2) == 0;
  o.parameters = (flags & 4) == 0;
  o.observables = (flags & 8) != 0;
  o.all_parameters = (flags & 16) == 0;
  o.float32_velocities = (flags & 32) != 0;
  o.config_bytes = 1 + b.u8() * 4u;
  o.chunk_rows = 1 + b.u8() % 8;  // the writer's default (256 KiB chunks) is slow to fuzz
  const std::uint8_t br = b.u8();
  o.breaks = br < 128 ? td::Break::none : static_cast<td::Break>(br % (static_cast<int>(td::Break::base_type) + 1));
  if (o.breaks != td::Break::none) {
    // The breaks edit fixed rows of the default layout: give them the default sizes.
    const td::Options defaults;
    o.slots = defaults.slots;
    o.particle_frames = defaults.particle_frames;
    o.contact_frames = defaults.contact_frames;
    o.contacts_per_frame = defaults.contacts_per_frame;
    o.samples = defaults.samples;
    o.contacts = o.timeseries = true;
  }
  if (b.u8() < 32) o.base_type = b.text();
  if (b.u8() < 32) o.gap_height = b.f64();

  const std::string path = (jam::fuzz::scratch_dir() / "schema.h5").string();
  td::Truth t = td::make_truth(o);
  const std::uint8_t truth_edits = b.u8() % 6;
  for (std::uint8_t i = 0; i < truth_edits; ++i) mutate_truth(t, b);
  try {
    td::Writer w(path, t);
    w.write_all();
    edit_file(path, b);
  } catch (const jam::Error&) {
    return 0;  // an edit the writer refused: nothing to read
  }
  try {
    (void)jam::fuzz::read_whole_dump(path);
  } catch (const jam::Error&) {
  }
  return 0;
}
