#pragma once
// An output folder checked before any work: created with its parents, then proven
// writable by creating (and removing) a file in it. Only creating a file tells for sure:
// permissions, a read-only mount, a full disk's inodes, a name taken by a file.
#include <filesystem>
#include <string>

namespace jam::schema {

// Throws jam::IoError "<dir>: cannot <what> (<reason>)", e.g. what = "write the analysis".
void require_output_folder(const std::filesystem::path& dir, const std::string& what);

}  // namespace jam::schema
