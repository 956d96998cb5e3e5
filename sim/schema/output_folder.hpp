#pragma once
// An output folder checked before any work: created with its parents, then proven
// writable by creating (and removing) a file in it. Only creating a file tells for sure:
// permissions, a read-only mount, a full disk's inodes, a name taken by a file.
#include <filesystem>
#include <string>

namespace jam::schema {

// Throws jam::IoError "<dir>: cannot <what> (<reason>)", e.g. what = "write the analysis".
void require_output_folder(const std::filesystem::path& dir, const std::string& what);

// The probe alone, in a folder that exists: a file of a name no other process uses is
// created exclusively (nothing of the caller's is truncated) and removed. Throws
// "<label>: cannot <what> (the folder is not writable: <reason>)".
void require_writable_folder(const std::filesystem::path& dir, const std::string& what, const std::string& label);

}  // namespace jam::schema
