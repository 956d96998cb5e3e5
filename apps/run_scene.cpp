#include "apps/run_scene.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>

#include "apps/run_report.hpp"
#include "apps/stop_signals.hpp"
#include "sim/output/checkpoint.hpp"
#include "sim/output/dump_writer.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"
#include "sim/core/world.hpp"
#include "sim/output/xdmf.hpp"

namespace jam::app {

void run_scene(const Scene& scene, const std::string& out_dir, bool progress) {
  if (scene.run.threads > 0) omp_set_num_threads(scene.run.threads);
  World w = make_world(scene);
  const double t_r = rayleigh_time(scene);
  std::printf("jamscope: %s: %zu particles, %zu walls, dt = %.4g s (%.3f t_R), %.4g s to simulate\n",
              scene.source_file.c_str(), w.p.size(), w.walls.size(), w.dt, w.dt / t_r, scene.run.duration);
  std::fflush(stdout);  // before the progress bar on stderr
  WallTrace trace;
  RunCallbacks cb;
  cb.on_output = [&](const World& ww) { trace.record(ww); };
  if (progress) cb.on_progress = [&](const World& ww, double el) { print_progress(ww, scene.run.duration, el); };
  const RunStats st = run_until(w, scene.run.duration, scene.run.output_interval, cb);
  if (progress) print_progress(w, scene.run.duration, st.wall_seconds);
  print_summary(w, st, trace, t_r);
  write_outputs(out_dir, w, st, trace, t_r, scene.source_file);
  std::printf("  outputs             %s/summary.json, %s/particles.csv\n", out_dir.c_str(), out_dir.c_str());
}

bool is_dump_path(const std::string& out) { return std::filesystem::path(out).extension() == ".h5"; }

namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ checks before any work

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

std::string checkpoint_path_for(const std::string& dump) { return dump + ".checkpoint"; }

// ------------------------------------------------------------------ fingerprints

// FNV-1a over a canonical text of everything the run is made of: a resume with other
// inputs would continue a different run into the same file.
struct Fingerprint {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void add(double v) { bytes(&v, sizeof v); }
  void add(std::int64_t v) { bytes(&v, sizeof v); }
  void add(std::uint64_t v) { bytes(&v, sizeof v); }
  void add(int v) { add(static_cast<std::int64_t>(v)); }
  void add(bool v) { add(static_cast<std::int64_t>(v)); }
  void add(const std::string& s) {
    add(static_cast<std::uint64_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void add(const Vec3& v) {
    add(v.x());
    add(v.y());
    add(v.z());
  }
};

std::string run_fingerprint(const Scene& s, const std::optional<SpreadingCase>& c, const std::string& rule) {
  Fingerprint f;
  f.add(s.domain.lower);
  f.add(s.domain.upper);
  f.add(s.run.time_step);
  f.add(s.run.time_step_fraction);
  f.add(s.run.force_time_step);
  f.add(s.run.duration);
  f.add(s.run.output_interval);
  f.add(s.run.gravity);
  f.add(s.run.skin);
  f.add(s.run.seed);  // not threads: results do not depend on them
  f.add(static_cast<int>(s.contact.adhesion_convention));
  f.add(s.contact.rolling_stiffness_factor);
  f.add(static_cast<int>(s.contact.friction_limit));
  f.add(static_cast<int>(s.contact.rolling_limit));
  for (const auto& m : s.materials) {
    f.add(m.name);
    f.add(m.density);
    f.add(m.youngs_modulus);
    f.add(m.poisson_ratio);
  }
  const auto interaction = [&](const InteractionSpec& i) {
    f.add(i.material_a);
    f.add(i.material_b);
    f.add(i.friction);
    f.add(i.restitution);
    f.add(i.rolling_friction);
    f.add(i.rolling_damping);
    f.add(i.surface_energy);
  };
  interaction(s.default_interaction);
  for (const auto& i : s.interactions) interaction(i);
  for (const auto& w : s.walls) {
    f.add(static_cast<int>(w.kind));
    f.add(w.name);
    f.add(w.material);
    f.add(w.point);
    f.add(w.normal);
    f.add(w.lower);
    f.add(w.upper);
    for (const auto& seg : w.motion.segments) {
      f.add(seg.t_begin);
      f.add(seg.t_end);
      f.add(seg.v_begin);
      f.add(seg.v_end);
    }
    f.add(w.top_z);
    f.add(w.cap_radius);
    f.add(w.cap_spacing);
    f.add(w.cap_jitter);
    f.add(w.cap_seed);
    if (w.kind == WallKind::cone) {  // only then: older runs keep their fingerprints
      f.add(w.lower_radius);
      f.add(w.upper_radius);
      f.add(w.height);
    }
  }
  for (const auto& p : s.particles) {
    f.add(p.id);
    f.add(p.position);
    f.add(p.velocity);
    f.add(p.angular_velocity);
    f.add(p.radius);
    f.add(p.material);
  }
  if (c) {  // the outputs' schedule is the case's, not the scene's
    f.add(c->frame_interval);
    f.add(c->contact_interval);
    f.add(c->contact_region);
    f.add(c->full_contact_interval);
    f.add(c->signal_interval);
  }
  if (!rule.empty()) f.add(rule);  // only then: older runs keep their fingerprints
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

// A digest of the final state (positions, velocities and angular velocities by id, every
// bit): two runs that print the same digest ended in the same state.
std::string state_digest(const World& w) {
  std::vector<std::size_t> order(w.p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return w.p.id[a] < w.p.id[b]; });
  Fingerprint f;
  for (std::size_t i : order) {
    f.add(w.p.id[i]);
    f.add(w.p.x[i]);
    f.add(w.p.v[i]);
    f.add(w.p.w[i]);
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

double file_megabytes(const std::string& path) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  return ec ? 0.0 : static_cast<double>(bytes) / 1e6;
}

}  // namespace

bool run_scene_to_dump(const Scene& scene, const DumpRunRequest& rq) {
  const std::string& out = rq.out;
  const std::string xdmf = xdmf_path_for(out), xdmf2 = xdmf2_path_for(out), ckpt = checkpoint_path_for(out);
  const std::string fingerprint = run_fingerprint(scene, rq.spreading, rq.finished_rule);

  // Everything that can be told before the work starts.
  std::optional<CheckpointInfo> info;
  if (rq.resume) {
    std::error_code ec;
    if (!fs::exists(out, ec)) throw IoError(out + ": no dump to resume (drop --resume to start a new run)");
    if (!fs::exists(ckpt, ec))
      throw IoError(ckpt + ": no checkpoint to resume from (the run stopped before its first frame; rerun with "
                           "--overwrite)");
    if (::access(out.c_str(), W_OK) != 0) throw IoError(out + ": cannot resume: the dump is not writable");
    info = read_checkpoint_info(ckpt);
    if (info->tags.fingerprint != fingerprint)
      throw IoError(ckpt + ": expected a checkpoint of these inputs (fingerprint " + fingerprint + "), got one of " +
                    "other inputs (" + info->tags.fingerprint + "); resume with exactly the options of the run that " +
                    "wrote it");
  } else {
    for (const std::string& p : {out, xdmf, xdmf2, ckpt}) {
      std::error_code ec;
      if (fs::exists(p, ec) && !rq.overwrite)
        throw IoError(p + ": already exists (pass --overwrite to replace it, or --resume to continue that run)");
    }
    require_writable(out);
  }

  if (scene.run.threads > 0) omp_set_num_threads(scene.run.threads);
  World w = make_world(scene);
  const double t_r = rayleigh_time(scene);
  const DumpSchedule schedule = rq.spreading ? spreading_schedule(*rq.spreading, w.dt) : scene_schedule(scene, w.dt);
  const double end_time = static_cast<double>(schedule.end_step) * w.dt;
  std::printf("jamscope: %s: %zu particles, %zu walls, dt = %.4g s (%.3f t_R), %.4g s to simulate\n",
              scene.source_file.c_str(), w.p.size(), w.walls.size(), w.dt, w.dt / t_r, end_time);

  DumpWriter dump = [&] {
    if (!rq.resume) {
      // Stale companions of an overwritten run must not outlive the new dump.
      std::error_code ec;
      fs::remove(ckpt, ec);
      fs::remove(xdmf, ec);
      fs::remove(xdmf2, ec);
      return DumpWriter::create(out, scene, w, rq.spreading ? spreading_dump_meta(*rq.spreading) : DumpMeta{});
    }
    const CheckpointTags tags = load_checkpoint(ckpt, w);
    std::printf("jamscope: resuming %s from %s at t = %.6g s (step %lld)\n", out.c_str(), ckpt.c_str(), w.time,
                static_cast<long long>(w.step));
    return DumpWriter::resume(out, scene, dump_counts_from(tags.counters, ckpt));
  }();
  std::fflush(stdout);  // before the progress bar on stderr

  WallTrace trace;
  DumpRunOptions o;
  o.checkpoint_path = ckpt;
  o.fingerprint = fingerprint;
  o.on_particle_frame = [&](const World& ww) { trace.record(ww); };
  if (rq.progress) o.on_progress = [&](const World& ww, double el) { print_progress(ww, end_time, el); };
  DumpRunResult res;
  try {
    StopPolicy policy;
    policy.message = "\njamscope: stopping after this step (Ctrl-C again to abort at once)\n";
    StopSignals signals(policy);
    o.stop = [](const World&) { return StopSignals::requested() != 0; };
    o.finished = rq.finished_when;
    res = run_with_dump(w, dump, schedule, o);
  } catch (const IoError& e) {
    // A full disk or a file-size limit: say what is kept and how to go on, once.
    std::string kept = "no checkpoint was written yet: rerun with --overwrite";
    try {
      const CheckpointInfo c = read_checkpoint_info(ckpt);
      char when[64];
      std::snprintf(when, sizeof when, "t = %.6g s (step %lld)", c.time, static_cast<long long>(c.step));
      kept = ckpt + " holds the state at " + when;  // a long path is never cut
    } catch (const Error&) {
    }
    throw IoError(std::string(e.what()) + "\n  the run stopped at step " + std::to_string(w.step) + " of " +
                  std::to_string(schedule.end_step) + "; " + out + " is readable up to its last flush and " + kept +
                  ". Once there is room, continue with:\n    " +
                  (rq.resume_command.empty() ? "jamscope simulate " + rq.inputs + " --out " + out + " --resume"
                                             : rq.resume_command));
  }
  if (rq.stats) *rq.stats = res.stats;
  const DumpCounts counts = dump.counts();
  const double write_s = dump.write_seconds();
  dump.close();

  if (rq.progress) print_progress(w, end_time, res.stats.wall_seconds);
  print_summary(w, res.stats, trace, t_r);
  if (rq.spreading) print_spread_layer(w, *rq.spreading);
  std::printf("  dump                %s, %.3g MB: %lld particle frames, %lld contact frames (%lld contacts), "
              "%lld wall samples\n",
              out.c_str(), file_megabytes(out), static_cast<long long>(counts.particle_frames),
              static_cast<long long>(counts.contact_frames), static_cast<long long>(counts.contact_rows),
              static_cast<long long>(counts.samples));
  std::printf("  beside it           %s (ParaView), %s (its legacy XDMF Reader, VisIt), %s (%lld checkpoints this "
              "session)\n",
              xdmf.c_str(), xdmf2.c_str(), ckpt.c_str(), static_cast<long long>(res.checkpoints));
  const double run_s = res.stats.wall_seconds;
  std::printf("  output cost         dump %.3g s, checkpoints %.3g s (%.1f%% of the run's %.3g s)\n", write_s,
              res.checkpoint_seconds, run_s > 0 ? 100.0 * (write_s + res.checkpoint_seconds) / run_s : 0.0, run_s);
  std::printf("  final state         t = %.6g s, step %lld, digest %s\n", w.time, static_cast<long long>(w.step),
              state_digest(w).c_str());
  if (res.stopped) {
    std::printf("\njamscope: interrupted at t = %.6g s (step %lld of %lld). The dump holds every frame so far and a\n"
                "final particle frame; the state is in %s. Continue the run with:\n"
                "  %s\n",
                w.time, static_cast<long long>(w.step), static_cast<long long>(schedule.end_step), ckpt.c_str(),
                (rq.resume_command.empty() ? "jamscope simulate " + rq.inputs + " --out " + out + " --resume"
                                           : rq.resume_command)
                    .c_str());
  } else if (res.finished_early) {
    std::printf("jamscope: the run ended at t = %.6g s (step %lld): %s\n", w.time, static_cast<long long>(w.step),
                rq.finished_rule.c_str());
  } else if (res.stats.steps == 0 && rq.resume) {
    std::printf("jamscope: %s was already complete; nothing to resume\n", out.c_str());
  }
  std::fflush(stdout);
  return !res.stopped;
}

}  // namespace jam::app
