#include "apps/run_scene.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "apps/run_report.hpp"
#include "apps/stop_signals.hpp"
#include "sim/output/checkpoint.hpp"
#include "sim/output/dump_writer.hpp"
#include "sim/output/run_files.hpp"
#include "sim/output/run_identity.hpp"
#include "sim/output/run_profile.hpp"
#include "sim/schema/errors.hpp"
#include "sim/core/world.hpp"

namespace jam::app {

void run_scene(const Scene& scene, const std::string& out_dir, bool progress) {
  if (scene.run.threads > 0) omp_set_num_threads(scene.run.threads);
  World world = make_world(scene);
  const double t_r = rayleigh_time(scene);
  std::printf("jamscope: %s: %zu particles, %zu walls, dt = %.4g s (%.3f t_R), %.4g s to simulate\n",
              scene.source_file.c_str(), world.p.size(), world.walls.size(), world.dt, world.dt / t_r, scene.run.duration);
  std::fflush(stdout);  // before the progress bar on stderr
  WallTrace trace;
  RunCallbacks cb;
  cb.on_output = [&](const World& ww) { trace.record(ww); };
  if (progress) cb.on_progress = [&](const World& ww, double el) { print_progress(ww, scene.run.duration, el); };
  const RunStats st = run_until(world, scene.run.duration, scene.run.output_interval, cb);
  if (progress) print_progress(world, scene.run.duration, st.wall_seconds);
  print_summary(world, st, trace, t_r);
  write_run_summary(out_dir, world, st, trace, t_r, scene.source_file);
  std::printf("  outputs             %s/summary.json, %s/particles.csv\n", out_dir.c_str(), out_dir.c_str());
}

bool is_dump_path(const std::string& out) { return std::filesystem::path(out).extension() == ".h5"; }

namespace {

namespace fs = std::filesystem;

double file_megabytes(const std::string& path) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  return ec ? 0.0 : static_cast<double>(bytes) / 1e6;
}

// A sample every simulated millisecond: some 600 in the paper case, each one pass over the list.
constexpr double kProfileInterval = 1e-3;

}  // namespace

bool run_scene_to_dump(const Scene& scene, const DumpRunRequest& rq) {
  const std::string& out = rq.out;
  const RunFiles files = run_files_for(out);
  const std::string &xdmf = files.xdmf, &xdmf2 = files.xdmf2, &ckpt = files.checkpoint;
  const std::string fingerprint = run_fingerprint(scene, rq.spreading, rq.finished_rule);

  // Everything that can be told before the work starts.
  if (rq.resume) {
    check_resume(files, fingerprint);
  } else {
    check_new_run(files, rq.overwrite);
  }

  if (scene.run.threads > 0) omp_set_num_threads(scene.run.threads);
  World world = make_world(scene);
  const double t_r = rayleigh_time(scene);
  const DumpSchedule schedule = rq.spreading ? spreading_schedule(*rq.spreading, world.dt) : scene_schedule(scene, world.dt);
  const double end_time = static_cast<double>(schedule.end_step) * world.dt;
  std::printf("jamscope: %s: %zu particles, %zu walls, dt = %.4g s (%.3f t_R), %.4g s to simulate\n",
              scene.source_file.c_str(), world.p.size(), world.walls.size(), world.dt, world.dt / t_r, end_time);

  CheckpointTags resumed;
  DumpWriter dump = [&] {
    if (!rq.resume) {
      remove_companions(files);
      return DumpWriter::create(out, scene, world, rq.spreading ? spreading_dump_meta(*rq.spreading) : DumpMeta{});
    }
    resumed = load_checkpoint(ckpt, world);
    const CheckpointTags& tags = resumed;
    std::printf("jamscope: resuming %s from %s at t = %.6g s (step %lld)\n", out.c_str(), ckpt.c_str(), world.time,
                static_cast<long long>(world.step));
    return DumpWriter::resume(out, scene, dump_counts_from(tags.counters, ckpt));
  }();
  std::fflush(stdout);  // before the progress bar on stderr

  WallTrace trace;
  RunProfile profile(std::max<std::int64_t>(1, std::llround(kProfileInterval / world.dt)),
                     rq.spreading ? spreading_phase_steps(spreading_layout(*rq.spreading), world.dt)
                                  : std::vector<std::int64_t>{});
  DumpRunOptions o;
  o.profile = &profile;
  o.checkpoint_path = ckpt;
  o.fingerprint = fingerprint;
  if (rq.resume) {
    o.resumed = &resumed;
    o.resumed_from = ckpt;
  }
  o.on_particle_frame = [&](const World& ww) { trace.record(ww); };
  if (rq.progress) o.on_progress = [&](const World& ww, double el) { print_progress(ww, end_time, el); };
  DumpRunResult res;
  try {
    StopPolicy policy;
    policy.message = "\njamscope: stopping after this step (Ctrl-C again to abort at once)\n";
    StopSignals signals(policy);
    o.stop = [](const World&) { return StopSignals::requested() != 0; };
    o.finished = rq.finished_when;
    res = run_with_dump(world, dump, schedule, o);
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
    throw IoError(std::string(e.what()) + "\n  the run stopped at step " + std::to_string(world.step) + " of " +
                  std::to_string(schedule.end_step) + "; " + out + " is readable up to its last flush and " + kept +
                  ". Once there is room, continue with:\n    " +
                  (rq.resume_command.empty() ? "jamscope simulate " + rq.inputs + " --out " + out + " --resume"
                                             : rq.resume_command));
  }
  if (rq.stats) *rq.stats = res.stats;
  const DumpCounts counts = dump.counts();
  const double write_s = dump.write_seconds();
  dump.close();

  if (rq.progress) print_progress(world, end_time, res.stats.wall_seconds);
  print_summary(world, res.stats, trace, t_r);
  const auto& samples = profile.samples();
  const std::vector<PhaseCost> phases = phase_costs(
      samples, rq.spreading ? spreading_phases(spreading_layout(*rq.spreading), samples, end_time, world.dt)
                            : std::vector<ProfilePhase>{{"run", 0.0, end_time}});
  try {
    write_profile_csv(files.profile_csv, samples);
    write_profile_json(files.profile_json, phases, samples);
    std::printf("  where the time went (c/p touching pairs, e/p list entries per particle; st/reb steps per rebuild; "
                "%s):\n%s",
                files.profile_json.c_str(), phase_table(phases).c_str());
    if (!samples.empty() && samples.front().step > 0)
      std::printf("  (the profile starts at step %lld: the run was resumed from a checkpoint written before profiles)\n",
                  static_cast<long long>(samples.front().step));
  } catch (const IoError& e) {
    // The dump is whole; a profile that cannot be written does not make the run a failure.
    std::fprintf(stderr, "jamscope: warning: %s\n", e.what());
  }
  if (rq.spreading) print_spread_layer(world, *rq.spreading);
  std::printf("  dump                %s, %.3g MB: %lld particle frames, %lld contact frames (%lld contacts), "
              "%lld wall samples\n",
              out.c_str(), file_megabytes(out), static_cast<long long>(counts.particle_frames),
              static_cast<long long>(counts.contact_frames), static_cast<long long>(counts.contact_rows),
              static_cast<long long>(counts.samples));
  if (res.capture)
    std::printf("  capture             %lld captures from %lld samples of the base force every %.3g s: %lld dense "
                "frames kept (the whole run, resumed sessions included)\n",
                static_cast<long long>(res.capture->captures), static_cast<long long>(res.capture->samples),
                schedule.capture.interval, static_cast<long long>(res.capture->frames_written));
  std::printf("  beside it           %s (ParaView), %s (its legacy XDMF Reader, VisIt), %s (%lld checkpoints this "
              "session)\n",
              xdmf.c_str(), xdmf2.c_str(), ckpt.c_str(), static_cast<long long>(res.checkpoints));
  const double run_s = res.stats.wall_seconds;
  std::printf("  output cost         dump %.3g s, checkpoints %.3g s (%.1f%% of the run's %.3g s)\n", write_s,
              res.checkpoint_seconds, run_s > 0 ? 100.0 * (write_s + res.checkpoint_seconds) / run_s : 0.0, run_s);
  std::printf("  final state         t = %.6g s, step %lld, digest %s\n", world.time, static_cast<long long>(world.step),
              state_digest(world).c_str());
  if (res.stopped) {
    std::printf("\njamscope: interrupted at t = %.6g s (step %lld of %lld). The dump holds every frame so far and a\n"
                "final particle frame; the state is in %s. Continue the run with:\n"
                "  %s\n",
                world.time, static_cast<long long>(world.step), static_cast<long long>(schedule.end_step), ckpt.c_str(),
                (rq.resume_command.empty() ? "jamscope simulate " + rq.inputs + " --out " + out + " --resume"
                                           : rq.resume_command)
                    .c_str());
  } else if (res.finished_early) {
    std::printf("jamscope: the run ended at t = %.6g s (step %lld): %s\n", world.time, static_cast<long long>(world.step),
                rq.finished_rule.c_str());
  } else if (res.stats.steps == 0 && rq.resume) {
    std::printf("jamscope: %s was already complete; nothing to resume\n", out.c_str());
  }
  std::fflush(stdout);
  return !res.stopped;
}

}  // namespace jam::app
