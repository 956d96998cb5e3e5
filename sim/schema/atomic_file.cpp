#include "sim/schema/atomic_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

#include "sim/schema/errors.hpp"

namespace jam::schema {

namespace fs = std::filesystem;

fs::path temporary_beside(const fs::path& path, bool keep_extension) {
  // pid and thread: two writers of one folder (a study's cases, a pool's figures drawn in
  // parallel) never share a temporary.
  std::string name = "." + path.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                     std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  if (keep_extension) name += path.extension().string();
  return path.parent_path() / name;
}

void write_through_temporary(const fs::path& path, const std::string& what,
                             const std::function<void(const fs::path& tmp)>& write, bool keep_extension) {
  const fs::path tmp = temporary_beside(path, keep_extension);
  std::string why;
  try {
    write(tmp);
  } catch (const std::exception& e) {
    why = e.what();
  }
  std::error_code ec;
  if (why.empty()) {
    fs::rename(tmp, path, ec);
    if (ec) why = "cannot move " + tmp.string() + " into place: " + ec.message();
  }
  if (!why.empty()) {
    fs::remove(tmp, ec);
    throw IoError(path.string() + ": cannot write the " + what + ", the previous one is kept (" + why + ")");
  }
}

void write_file_atomically(const fs::path& path, const std::string& text, const std::string& what) {
  write_through_temporary(path, what, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) throw IoError(tmp.string() + ": " + std::strerror(errno));
  });
}

}  // namespace jam::schema
