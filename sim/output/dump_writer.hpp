#pragma once
// The solver's side of the dump (docs/dump-schema.md, docs/dump-format.md): DumpWriter
// writes one HDF5 file per run through the h5 layer, with its XDMF sidecar; DumpSchedule
// says which outputs fall on which step; run_with_dump is the run loop that feeds both,
// checkpoints at every particle frame and stops cleanly when asked (Ctrl-C), so that a run
// continued with --resume writes the same file as one that was never stopped.
//
// Storage is per slot: slot k is particle k of the initial Scene (its id is looked up once,
// at the start); a particle that left the box keeps its slot, with id -1 and NaN state.
// No HDF5 type appears here: the writer holds an h5::File behind a pointer.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "sim/output/capture_trigger.hpp"
#include "sim/output/checkpoint.hpp"
#include "sim/output/contact_capture.hpp"
#include "sim/output/contact_records.hpp"
#include "sim/core/run_loop.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/core/world.hpp"

namespace jam {

// Case values of /parameters that the Scene cannot tell (the spreading case's timeline
// and layout). For a scene not built from a SpreadingCase they stay empty and the dump
// lacks those attributes (the reader then notes which analyses that rules out). The
// others (base_type, base_top_z, base_roughness_ra, d90, surface_energy and its
// convention, time_step, seed, config) come from the Scene and World.
struct DumpMeta {
  std::string author;  // /h5md/author name; empty: $USER, else "unknown"
  std::optional<double> gap_height, blade_speed, blade_thickness;       // [m], [m s-1], [m]
  std::optional<double> lift_start_time, motion_start_time;             // [s]
  std::optional<double> blade_start_x, layer_x_min, layer_x_max;        // [m]
};
DumpMeta spreading_dump_meta(const SpreadingCase& c);

// Rows written so far. After flush() they are all on disk; a checkpoint stores them so a
// resumed run can cut the dump back to exactly these.
struct DumpCounts {
  std::int64_t particle_frames = 0;  // T
  std::int64_t contact_frames = 0;   // C
  std::int64_t contact_rows = 0;     // M
  std::int64_t samples = 0;          // S (wall signals)
  bool operator==(const DumpCounts&) const = default;
};
std::map<std::string, std::int64_t> dump_counters(const DumpCounts& c);
// Throws IoError (naming `source`) when a counter is missing.
DumpCounts dump_counts_from(const std::map<std::string, std::int64_t>& counters, const std::string& source);

class DumpWriter {
 public:
  // Creates (truncates) the dump and writes everything fixed: /h5md, box origin, radius
  // and species by slot, /parameters and its walls, and the empty extendible datasets.
  // With the scene's capture on, /contacts/capture says why each frame was written and
  // /parameters holds the settings (capture_*).
  static DumpWriter create(const std::string& path, const Scene& scene, const World& world, const DumpMeta& meta);
  // Reopens a dump read-write to continue it: cuts every extendible dataset back to
  // `counts` (rows written after the checkpoint are dropped) and rewrites the sidecar.
  // Throws IoError when the file has fewer rows than `counts` or another slot count.
  static DumpWriter resume(const std::string& path, const Scene& scene, const DumpCounts& counts);

  DumpWriter(DumpWriter&&) noexcept;
  DumpWriter& operator=(DumpWriter&&) noexcept;
  ~DumpWriter();  // closes (writing buffered signals) and swallows errors; call close() to see them

  // One particle frame at world.step (position, velocity, angular velocity, id by slot, box),
  // then flush() and the XDMF sidecar.
  void write_particle_frame(const World& world);
  // The contacts of this step (all, or those whose point lies in the region), with
  // /contacts/region_limited = 1 for a limited frame and /contacts/region its bounds; then flush().
  void write_contact_frame(const World& world, const std::optional<XzRegion>& region = std::nullopt);
  // A contact frame collected earlier (contact_capture.hpp holds frames back until it knows
  // whether a capture wants them), with why it is written; no flush.
  void write_contact_records(std::int64_t step, double time, const std::vector<ContactRecord>& rows,
                             const std::optional<XzRegion>& region, CaptureCode why);
  // One row of wall signals (base and blade force, blade position), buffered in memory and
  // appended in blocks: at every flush(), and at least every 0.05 s of wall-clock time.
  void write_signals(const World& world);
  // Appends buffered signals and flushes the file (H5Fflush): what was written so far is on
  // disk and readable from a copy, or after a crash.
  void flush();
  void close();

  DumpCounts counts() const;            // including buffered signals
  std::int64_t last_particle_step() const;  // step of the last particle frame, -1 if none
  bool has_signals() const;             // false when the scene lacks a "base" or a "blade" wall
  const std::string& path() const;
  const std::string& xdmf_path() const;
  double write_seconds() const;         // wall-clock time spent writing [s]

  struct State;

 private:
  explicit DumpWriter(std::unique_ptr<State> s);
  State& live() const;  // throws IoError after close()
  std::unique_ptr<State> s_;
};

// Which outputs fall on which step. An interval of n steps puts its outputs on the steps
// that are multiples of n (step 0 included); 0 switches that output off. The last step
// (end_step) gets a particle frame, a full contact frame (if contacts are on at all) and a
// signal row (if signals are on), so every run ends with the complete final state.
struct DumpSchedule {
  std::int64_t end_step = 0;
  std::int64_t particle_every = 0;      // 0: first and last step only
  std::int64_t contact_every = 0;       // region-limited contact frames
  std::int64_t full_contact_every = 0;  // full contact frames (take precedence)
  std::int64_t signal_every = 0;
  double contact_region = 0.0;          // half-size of the region around the blade's bottom edge [m]
  double base_top_z = 0.0;              // the region's floor lies 0.1 mm below it [m]
  CaptureSettings capture;              // jam-triggered dense frames near the blade edge (contact_capture.hpp)

  bool particle_frame_due(std::int64_t step) const;
  bool full_contact_frame_due(std::int64_t step) const;
  bool limited_contact_frame_due(std::int64_t step) const;  // and not a full one
  bool signals_due(std::int64_t step) const;
};

// The spreading case's intervals (frame_interval, contact_interval, full_contact_interval,
// signal_interval, contact_region) in steps of dt, to the case's end time.
DumpSchedule spreading_schedule(const SpreadingCase& c, double dt);
// A scene file's: particle frames, full contact frames and signals every
// run.output_interval (0: start and end only), no region-limited frames.
DumpSchedule scene_schedule(const Scene& s, double dt);

// The region around the blade's bottom edge: x in [rear - h, front + h], z in
// [base_top - 0.1 mm, bottom + h] (h = schedule.contact_region). Empty without a blade.
std::optional<XzRegion> blade_edge_region(const World& world, const DumpSchedule& schedule);

class ContactCapture;
class RunProfile;

// Writes whatever the schedule has for world.step. Returns true when that included a particle
// frame. With a capture, contact frames go through it (and it is drained at the end step).
bool write_due_outputs(DumpWriter& dump, const World& world, const DumpSchedule& schedule,
                       ContactCapture* capture = nullptr);

struct DumpRunOptions {
  std::string checkpoint_path;  // empty: no checkpoints
  std::string fingerprint;      // stored in every checkpoint (a resume compares it)
  // Asked before every step; true stops the run as Ctrl-C does.
  std::function<bool(const World&)> stop;
  // Asked after every scheduled particle frame; true ends the run there as complete
  // (the heap is at rest): no further outputs, and `finished_early` says so.
  std::function<bool(const World&)> finished;
  std::function<void(const World&)> on_particle_frame;
  std::function<void(const World&, double elapsed_s)> on_progress;
  double progress_period = 1.0;  // [s] wall clock
  // The checkpoint a resumed run loaded (its capture state continues); null for a new run.
  const CheckpointTags* resumed = nullptr;
  std::string resumed_from;  // its file, for messages
  // Sampled after every step it asks for, at every checkpoint and at the end; saved in the
  // checkpoints (a resume restores it). Null: no profile.
  RunProfile* profile = nullptr;
};

struct DumpRunResult {
  RunStats stats;
  bool stopped = false;            // stop() said so before the end
  bool finished_early = false;     // finished() said so before the end
  double checkpoint_seconds = 0.0;  // wall-clock time spent writing checkpoints [s]
  std::int64_t checkpoints = 0;
  std::optional<CaptureCounts> capture;  // with capture on
};

// Runs world to schedule.end_step writing the dump. A fresh dump (no particle frame yet) first
// gets the outputs of the current step. After every scheduled particle frame the dump is
// flushed and, with a checkpoint path, the state saved with the dump's counts. When stop()
// asks, the run ends after the current step: buffered signals are written, a checkpoint is
// saved, and a final particle frame is added if the step has none. That extra frame is not
// in the checkpoint's counts, so a resume drops it and the dump continues on schedule. The
// caller closes the dump.
DumpRunResult run_with_dump(World& world, DumpWriter& dump, const DumpSchedule& schedule, const DumpRunOptions& options);

}  // namespace jam
