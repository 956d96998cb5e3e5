#pragma once
// The files of a run that writes a dump, and the rules for starting one there or resuming
// one: the dump, its two XDMF sidecars and its checkpoint (sim/output/checkpoint.hpp).
// Whether a checkpoint may continue a run is decided here, once, for every command that
// runs the solver.
#include <string>

#include "sim/output/checkpoint.hpp"

namespace jam {

struct RunFiles {
  std::string dump, xdmf, xdmf2, checkpoint;
  std::string profile_csv, profile_json;  // where the run spent its time (run_profile.hpp)
};
// "run.h5" -> run.h5, run.xdmf, run.xdmf2, run.h5.checkpoint, run.profile.csv, run.profile.json.
RunFiles run_files_for(const std::string& dump);

// A resume: the dump and its checkpoint exist, the dump is writable and the checkpoint was
// written by a run of these inputs (`fingerprint`, run_identity.hpp). Returns the
// checkpoint's header; throws jam::IoError naming the file and what to do instead.
CheckpointInfo check_resume(const RunFiles& f, const std::string& fingerprint);

// A new run: none of the files exists (unless overwrite) and the dump can be created
// there. Throws jam::IoError naming the file.
void check_new_run(const RunFiles& f, bool overwrite);

// The checkpoint and sidecars of an overwritten run, which must not outlive the new dump.
void remove_companions(const RunFiles& f);

}  // namespace jam
