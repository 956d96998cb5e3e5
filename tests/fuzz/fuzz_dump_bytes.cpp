// Any bytes as a dump: the reader must refuse what is not a schema dump with a jam::Error,
// whatever libhdf5 makes of it. The seeds are small valid dumps (fuzz_seed_dumps), so the
// mutations start from real superblocks, object headers and chunks.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/schema/errors.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/read_whole_dump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path =
      jam::fuzz::write_scratch("bytes.h5", {reinterpret_cast<const char*>(data), size}).string();
  try {
    (void)jam::fuzz::read_whole_dump(path);
  } catch (const jam::Error&) {
  }
  return 0;
}
