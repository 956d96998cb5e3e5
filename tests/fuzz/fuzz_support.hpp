#pragma once
// What every fuzz target shares: where it writes the bytes it is given (the readers take
// paths, as the commands do), how one input is split into several files, and the rule
// that decides what counts as a finding.
//
// The rule: a reader may refuse any input, but only with a jam::Error (its message names
// the file, the key and what was expected). Any other exception escapes the target, and
// libFuzzer reports it as a crash, as it does for a sanitizer report, a timeout or
// running out of memory.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace jam::fuzz {

// A folder of this process on a RAM disk when there is one (/dev/shm), else in TMPDIR.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path base = "/dev/shm";
    if (!std::filesystem::is_directory(base)) base = std::filesystem::temp_directory_path();
    std::filesystem::path d = base / ("jamscope-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_scratch(const std::string& name, std::string_view bytes) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

// The input cut at NUL bytes into at most `parts` pieces (the last keeps any further NULs);
// missing pieces are empty. The seed corpora join real files with NULs.
inline std::vector<std::string_view> split_parts(const std::uint8_t* data, std::size_t size,
                                                 std::size_t parts) {
  std::vector<std::string_view> out;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (out.size() + 1 < parts) {
    const std::size_t nul = rest.find('\0');
    if (nul == std::string_view::npos) break;
    out.push_back(rest.substr(0, nul));
    rest.remove_prefix(nul + 1);
  }
  out.push_back(rest);
  out.resize(parts);
  return out;
}

}  // namespace jam::fuzz
