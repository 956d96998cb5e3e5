#include "sim/output/run_files.hpp"

#include <unistd.h>

#include <filesystem>

#include "sim/output/xdmf.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"

namespace jam {

namespace fs = std::filesystem;

namespace {

// Creating a file is the only sure test that one can be created there (permissions,
// read-only mounts, a missing directory, a name that is a directory).
void require_writable(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw IoError(path + ": expected a file name for the dump, got a directory");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw IoError(path + ": cannot write the dump: directory " + dir.string() + " does not exist");
  schema::require_writable_folder(dir, "write the dump", path);
}

}  // namespace

RunFiles run_files_for(const std::string& dump) {
  // Named as the XDMF sidecars are: "run.h5" -> "run.profile.csv", anything else + ".profile.csv".
  const fs::path p(dump);
  const std::string stem = p.extension() == ".h5" ? fs::path(p).replace_extension().string() : dump;
  return {dump, xdmf_path_for(dump), xdmf2_path_for(dump), dump + ".checkpoint", stem + ".profile.csv",
          stem + ".profile.json"};
}

CheckpointInfo check_resume(const RunFiles& f, const std::string& fingerprint) {
  std::error_code ec;
  if (!fs::exists(f.dump, ec)) throw IoError(f.dump + ": no dump to resume (drop --resume to start a new run)");
  if (!fs::exists(f.checkpoint, ec))
    throw IoError(f.checkpoint +
                  ": no checkpoint to resume from (the run stopped before its first frame; rerun with --overwrite)");
  if (::access(f.dump.c_str(), W_OK) != 0) throw IoError(f.dump + ": cannot resume: the dump is not writable");
  CheckpointInfo info = read_checkpoint_info(f.checkpoint);
  if (info.tags.fingerprint != fingerprint)
    throw IoError(f.checkpoint + ": expected a checkpoint of these inputs (fingerprint " + fingerprint +
                  "), got one of other inputs (" + info.tags.fingerprint +
                  "); resume with exactly the options of the run that wrote it");
  return info;
}

void check_new_run(const RunFiles& f, bool overwrite) {
  for (const std::string& p : {f.dump, f.xdmf, f.xdmf2, f.checkpoint, f.profile_csv, f.profile_json}) {
    std::error_code ec;
    if (fs::exists(p, ec) && !overwrite)
      throw IoError(p + ": already exists (pass --overwrite to replace it, or --resume to continue that run)");
  }
  require_writable(f.dump);
}

void remove_companions(const RunFiles& f) {
  std::error_code ec;
  fs::remove(f.checkpoint, ec);
  fs::remove(f.xdmf, ec);
  fs::remove(f.xdmf2, ec);
  fs::remove(f.profile_csv, ec);
  fs::remove(f.profile_json, ec);
}

}  // namespace jam
