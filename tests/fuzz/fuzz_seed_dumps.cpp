// Writes the seed corpus of fuzz_dump_bytes: small valid dumps, with and without each
// optional group, float32 velocities, and every deliberate break of the test writer.
//   fuzz_seed_dumps DIR
#include <filesystem>
#include <iostream>
#include <string>

#include "tests/support/synthetic_dump.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seed_dumps DIR\n";
    return 2;
  }
  namespace td = jam::testdump;
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, td::Options o) {
    o.samples = 12;
    o.config_bytes = 64;
    o.chunk_rows = 4;  // small chunks: fast to read, and frames that straddle them
    td::write_synthetic((dir / (name + ".h5")).string(), o);
  };
  write("valid", {});
  td::Options o;
  o.contacts = false;
  write("no-contacts", o);
  o = {};
  o.timeseries = false;
  o.parameters = false;
  write("no-timeseries-parameters", o);
  o = {};
  o.float32_velocities = true;
  o.observables = true;
  write("float32-observables", o);
  for (int b = 1; b <= static_cast<int>(td::Break::base_type); ++b) {
    o = {};
    o.breaks = static_cast<td::Break>(b);
    write("break-" + std::to_string(b), o);
  }
  return 0;
}
