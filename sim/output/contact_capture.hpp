#pragma once
// Jam-triggered contact capture: dense contact frames near the blade edge while the base
// force is above its running baseline (capture_trigger.hpp), with the frames of `pre` before
// the rise and `post` after the fall.
//
// Every capture interval the blade-edge contacts are collected and the base force fed to the
// trigger. The frames pass through a delay line `pre` long, with the scheduled frames of the
// run among them, so the dump's frames stay in time order: a frame leaves the line once it is
// older than `pre`, and is written if it was scheduled or a capture wanted it (why, in
// /contacts/capture: CaptureCode). When a capture starts, the sampled frames still in the
// line are kept as `before_rise`. At the end of the run the line is written out.
//
// The trigger's window and the frames held back go into each checkpoint (save/restore), so a
// stopped and resumed run writes the same dump as one that never stopped.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "sim/output/capture_trigger.hpp"
#include "sim/output/checkpoint.hpp"
#include "sim/output/contact_records.hpp"

namespace jam {

class DumpWriter;

struct CaptureCounts {
  std::int64_t samples = 0;        // trigger samples (capture steps)
  std::int64_t captures = 0;       // captures begun
  std::int64_t frames_written = 0; // captured frames in the dump (not counting scheduled ones)
};

class ContactCapture {
 public:
  ContactCapture(const CaptureSettings& settings, double dt);

  std::int64_t every() const { return every_; }  // capture steps: multiples of this
  bool sample_due(std::int64_t step) const { return step % every_ == 0; }

  // One step's contact frame: `sample` when it is a capture step (the push on the base goes to the
  // trigger), `scheduled` when the run's schedule wants a frame here (its region: nullopt for a
  // full frame). `edge` is the blade-edge region of the capture frames. Writes what leaves the
  // delay line.
  void on_step(DumpWriter& dump, const World& world, double base_push, bool sample,
               const std::optional<std::optional<XzRegion>>& scheduled, const std::optional<XzRegion>& edge);
  // Writes every frame still held that is kept or scheduled (the end of the run).
  void drain(DumpWriter& dump);

  CaptureCounts counts() const;
  void save(CheckpointTags& tags) const;
  // Throws IoError naming `source` when the checkpoint lacks the capture's state or holds a bad one.
  void restore(const CheckpointTags& tags, const std::string& source);

 private:
  struct Pending {
    std::int64_t step = 0;
    double time = 0.0;
    std::vector<ContactRecord> rows;
    std::optional<XzRegion> region;
    bool scheduled = false, sample = false, keep = false;
    CaptureCode code = CaptureCode::scheduled;
  };
  void write(DumpWriter& dump, const Pending& p);

  CaptureSettings settings_;
  std::int64_t every_ = 1;
  double dt_ = 0.0;
  CaptureTrigger trigger_;
  std::deque<Pending> line_;
  CaptureCounts counts_;
};

}  // namespace jam
