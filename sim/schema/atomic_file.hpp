#pragma once
// Files replaced in one step. Every file jamscope writes for others to read while it runs (a
// dump's sidecar, a checkpoint, a page, a figure, a run record) goes through a temporary
// beside it and one rename: a reader sees the old file or the new one, never a part, and a
// write that fails (a full disk) leaves the old one and no temporary.
#include <filesystem>
#include <functional>
#include <string>

namespace jam::schema {

// A temporary beside `path` that no other writer uses: hidden, ".<name>.tmp<pid>-<thread>",
// with path's extension appended when keep_extension (for writers that choose the format by
// it, as OpenCV's imwrite does).
std::filesystem::path temporary_beside(const std::filesystem::path& path, bool keep_extension = false);

// `write` fills the temporary; it then replaces `path`. Whatever `write` throws (or a failed
// rename) removes the temporary and becomes jamscope::IoError "<path>: cannot write the
// <what>, the previous one is kept (<reason>)".
void write_through_temporary(const std::filesystem::path& path, const std::string& what,
                             const std::function<void(const std::filesystem::path& tmp)>& write,
                             bool keep_extension = false);

// The same for a text.
void write_file_atomically(const std::filesystem::path& path, const std::string& text,
                           const std::string& what = "file");

}  // namespace jam::schema
