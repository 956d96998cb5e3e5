// The LIGGGHTS/LAMMPS text the import reads (analysis/io_import/liggghts_text.hpp): the
// same bytes as a `dump custom` of particles, a `dump local` of contacts (the header's
// own column names, and the names given by option) and a `fix print` table of wall forces.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/io_import/liggghts_text.hpp"
#include "sim/schema/errors.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace io = jam::io_import;

namespace {

// The fields the import asks of pair contacts and of wall signals.
const std::vector<std::string> pair_fields = {"id1", "id2", "x1", "y1", "z1", "x2", "y2", "z2", "fx", "fy", "fz",
                                              "fnx", "fny", "fnz", "ftx", "fty", "ftz", "delta"};
const std::vector<std::string> signal_fields = {"step", "time", "base_fx", "base_fy", "base_fz",
                                                "blade_fx", "blade_fy", "blade_fz", "blade_x", "blade_z"};

template <class F>
void refused_or_read(F&& f) {
  try {
    f();
  } catch (const jam::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = jam::fuzz::write_scratch("text.dump", {reinterpret_cast<const char*>(data), size}).string();
  refused_or_read([&] {
    io::AtomDumpReader r(path);
    io::AtomSnapshot s;
    for (int k = 0; k < 64 && r.next(s); ++k) {
    }
  });
  refused_or_read([&] {
    io::LocalDumpReader r(path, pair_fields, {}, "--pair-columns");
    io::LocalSnapshot s;
    for (int k = 0; k < 64 && r.next(s); ++k) {
      for (std::size_t f = 0; f < r.field_count(); ++f) (void)r.has(f);
    }
  });
  refused_or_read([&] {
    io::LocalDumpReader r(path, pair_fields,
                          io::parse_column_names("x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz fnx fny fnz ftx fty ftz delta"),
                          "--pair-columns");
    io::LocalSnapshot s;
    for (int k = 0; k < 64 && r.next(s); ++k) {
    }
  });
  refused_or_read([&] { (void)io::read_table(path, signal_fields, {}, "--signal-columns"); });
  return 0;
}
