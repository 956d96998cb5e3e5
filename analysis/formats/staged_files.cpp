#include "analysis/formats/staged_files.hpp"


#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "sim/schema/errors.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::formats {

namespace fs = std::filesystem;

StagedFiles::~StagedFiles() {
  std::error_code ec;
  for (const auto& f : files_)
    if (!f.tmp.empty()) fs::remove(f.tmp, ec);
}

fs::path StagedFiles::add(const std::string& name, const void* data, std::size_t size) {
  const fs::path target = dir_ / name;
  const fs::path tmp = schema::temporary_beside(target);
  files_.push_back({tmp, target});
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw IoError(target.string() + ": cannot write (" + tmp.string() + ": " + std::strerror(errno) + ")");
  return target;
}

void StagedFiles::commit() {
  for (auto& f : files_) {
    std::error_code ec;
    fs::rename(f.tmp, f.target, ec);
    if (ec) throw IoError(f.target.string() + ": cannot move into place (" + ec.message() + ")");
    f.tmp.clear();
  }
}

}  // namespace jam::formats
