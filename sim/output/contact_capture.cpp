#include "sim/output/contact_capture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sim/output/dump_writer.hpp"
#include "sim/schema/errors.hpp"

namespace jam {

namespace {

constexpr const char* kTrigger = "capture_trigger";
constexpr const char* kFrames = "capture_frames";
constexpr const char* kCounts = "capture_counts";
constexpr std::size_t kFrameInts = 7, kFrameReals = 5, kRowInts = 2, kRowReals = 10;

}  // namespace

namespace {

// The settings with the interval the samples really come at: a whole number of steps.
CaptureSettings on_steps(CaptureSettings s, std::int64_t every, double dt) {
  s.interval = static_cast<double>(every) * dt;
  return s;
}

}  // namespace

ContactCapture::ContactCapture(const CaptureSettings& settings, double dt)
    : settings_(settings),
      every_(std::max<std::int64_t>(1, std::llround(settings.interval / dt))),
      dt_(dt),
      trigger_(on_steps(settings, every_, dt)) {}

void ContactCapture::write(DumpWriter& dump, const Pending& p) {
  dump.write_contact_records(p.step, p.time, p.rows, p.region, p.code);
  if (!p.scheduled) ++counts_.frames_written;
}

void ContactCapture::on_step(DumpWriter& dump, const World& world, double base_push, bool sample,
                             const std::optional<std::optional<XzRegion>>& scheduled, const std::optional<XzRegion>& edge) {
  if (!sample && !scheduled) return;
  Pending p;
  p.step = world.step;
  p.time = world.time;
  p.scheduled = scheduled.has_value();
  p.sample = sample;
  p.region = scheduled ? *scheduled : edge;
  if (sample) {
    ++counts_.samples;
    const CaptureTrigger::Phase phase = trigger_.feed(base_push);
    if (trigger_.started())
      for (Pending& q : line_)
        if (q.sample && !q.keep && !q.scheduled) {
          q.keep = true;
          q.code = CaptureCode::before_rise;
        }
    if (phase != CaptureTrigger::Phase::idle) {
      p.keep = true;
      if (!p.scheduled) p.code = phase == CaptureTrigger::Phase::active ? CaptureCode::above_threshold : CaptureCode::after_fall;
    }
  }
  p.rows = collect_contacts(world, p.region);
  line_.push_back(std::move(p));
  // Half a step of slack: times are sums of dt and need not land on the same double twice.
  const double oldest = world.time - settings_.pre - 0.5 * dt_;
  while (!line_.empty() && line_.front().time < oldest) {
    if (line_.front().scheduled || line_.front().keep) write(dump, line_.front());
    line_.pop_front();
  }
}

void ContactCapture::drain(DumpWriter& dump) {
  for (const Pending& p : line_)
    if (p.scheduled || p.keep) write(dump, p);
  line_.clear();
}

CaptureCounts ContactCapture::counts() const {
  CaptureCounts c = counts_;
  c.captures = trigger_.captures();
  return c;
}

void ContactCapture::save(CheckpointTags& tags) const {
  tags.reals[kTrigger] = trigger_.state_reals();
  tags.ints[kTrigger] = trigger_.state_ints();
  tags.ints[kCounts] = {counts_.samples, counts_.frames_written};
  std::vector<std::int64_t>& ints = tags.ints[kFrames];
  std::vector<double>& reals = tags.reals[kFrames];
  ints.clear();
  reals.clear();
  for (const Pending& p : line_) {
    ints.insert(ints.end(), {p.step, p.region ? 1 : 0, p.scheduled ? 1 : 0, p.sample ? 1 : 0, p.keep ? 1 : 0,
                             static_cast<std::int64_t>(p.code), static_cast<std::int64_t>(p.rows.size())});
    const XzRegion r = p.region.value_or(XzRegion{0.0, 0.0, 0.0, 0.0});
    reals.insert(reals.end(), {p.time, r.x_min, r.x_max, r.z_min, r.z_max});
    for (const ContactRecord& c : p.rows) {
      ints.insert(ints.end(), {c.id_a, c.id_b});
      for (const Vec3* v : {&c.normal_force, &c.tangential_force, &c.point}) reals.insert(reals.end(), {v->x(), v->y(), v->z()});
      reals.push_back(c.overlap);
    }
  }
}

void ContactCapture::restore(const CheckpointTags& tags, const std::string& source) {
  const auto bad = [&](const std::string& what) {
    throw IoError(source + ": capture state: " + what + " (a checkpoint of a run with capture on was expected)");
  };
  for (const char* key : {kTrigger, kFrames})
    if (!tags.reals.count(key) || !tags.ints.count(key)) bad(std::string("missing ") + key);
  if (!tags.ints.count(kCounts) || tags.ints.at(kCounts).size() != 2) bad(std::string("missing ") + kCounts);
  try {
    trigger_.restore(tags.reals.at(kTrigger), tags.ints.at(kTrigger));
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
  counts_.samples = tags.ints.at(kCounts)[0];
  counts_.frames_written = tags.ints.at(kCounts)[1];
  const std::vector<std::int64_t>& ints = tags.ints.at(kFrames);
  const std::vector<double>& reals = tags.reals.at(kFrames);
  line_.clear();
  std::size_t i = 0, r = 0;
  while (i < ints.size()) {
    if (i + kFrameInts > ints.size() || r + kFrameReals > reals.size()) bad("a frame cut short");
    Pending p;
    p.step = ints[i];
    const bool region = ints[i + 1] != 0;
    p.scheduled = ints[i + 2] != 0;
    p.sample = ints[i + 3] != 0;
    p.keep = ints[i + 4] != 0;
    if (ints[i + 5] < 0 || ints[i + 5] > 3 || ints[i + 6] < 0) bad("a frame with a bad code or row count");
    p.code = static_cast<CaptureCode>(ints[i + 5]);
    const auto rows = static_cast<std::size_t>(ints[i + 6]);
    i += kFrameInts;
    p.time = reals[r];
    if (region) p.region = XzRegion{reals[r + 1], reals[r + 2], reals[r + 3], reals[r + 4]};
    r += kFrameReals;
    if (i + kRowInts * rows > ints.size() || r + kRowReals * rows > reals.size()) bad("a frame's rows cut short");
    p.rows.resize(rows);
    for (ContactRecord& c : p.rows) {
      c.id_a = ints[i];
      c.id_b = ints[i + 1];
      i += kRowInts;
      c.normal_force = Vec3(reals[r], reals[r + 1], reals[r + 2]);
      c.tangential_force = Vec3(reals[r + 3], reals[r + 4], reals[r + 5]);
      c.point = Vec3(reals[r + 6], reals[r + 7], reals[r + 8]);
      c.overlap = reals[r + 9];
      r += kRowReals;
    }
    line_.push_back(std::move(p));
  }
  if (r != reals.size()) bad("reals left over");
}

}  // namespace jam
