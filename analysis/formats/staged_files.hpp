#pragma once
// Output files written to temporaries in their folder and renamed into place together, so
// a failure while writing leaves the folder as it was and a reader never sees half a file.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace jam::formats {

class StagedFiles {
 public:
  explicit StagedFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();  // removes what was not committed

  // Writes the temporary now; throws jam::IoError naming the target.
  std::filesystem::path add(const std::string& name, const void* data, std::size_t size);
  std::filesystem::path add(const std::string& name, const std::string& text) {
    return add(name, text.data(), text.size());
  }
  // Renames in the order added: add the file that marks a complete output (summary.json) last.
  void commit();

 private:
  struct Staged {
    std::filesystem::path tmp, target;
  };
  std::filesystem::path dir_;
  std::vector<Staged> files_;
};

}  // namespace jam::formats
