#include "sim/schema/output_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "sim/schema/errors.hpp"

namespace jam::schema {

void require_output_folder(const std::filesystem::path& dir, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw IoError(dir.string() + ": cannot " + what + " (a file of that name exists; expected a folder)");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot " + what + " (cannot create the folder: " + ec.message() + ")");
  require_writable_folder(dir, what, dir.string());
}

void require_writable_folder(const std::filesystem::path& dir, const std::string& what, const std::string& label) {
  const std::filesystem::path probe = dir / (".jamscope-write-test-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw IoError(label + ": cannot " + what + " (the folder is not writable: " + std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace jam::schema
