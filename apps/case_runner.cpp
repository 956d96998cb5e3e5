#include "apps/case_runner.hpp"

#include <chrono>
#include <cstdio>
#include <system_error>

#include "analysis/pipeline/analysis_outputs.hpp"
#include "analysis/report/case_report.hpp"
#include "apps/case_options.hpp"
#include "apps/run_scene.hpp"
#include "apps/shell_text.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"
#include "sim/scene/psd.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::app {

namespace fs = std::filesystem;

SpreadingCase spreading_case_of(const formats::CaseSpec& spec) {
  SpreadingCase c = spreading_preset(spec.preset);
  c.gap_height = spec.gap_height;
  c.base = parse_base_type(spec.base);
  c.seed = static_cast<std::uint64_t>(spec.seed);
  for (const auto& s : spec.sets) apply_case_setting(c, s);
  for (const auto& w : check_spreading_case(c)) std::fprintf(stderr, "jamscope: warning: %s\n", w.c_str());
  return c;
}

double heap_d90(const SpreadingCase& c) {
  return number_percentile(sample_diameters(c.psd, c.heap_particles, c.seed), 0.9);
}

std::string run_command_for(const formats::CaseSpec& spec, const fs::path& dir) {
  std::string cmd = "jamscope run --preset " + shell_word(spec.preset) + " --gap " +
                    shell_word(schema::number_text(spec.gap_height)) + " --base " + shell_word(spec.base) +
                    " --seed " + std::to_string(spec.seed);
  for (const auto& s : spec.sets) cmd += " --set " + shell_word(s);
  return cmd + " --out " + shell_word(dir.string());
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void remove_case_files(const fs::path& dir) {
  std::error_code ec;
  for (const char* f : {"run.h5", "run.xdmf", "run.xdmf2", "run.h5.checkpoint", "report.html", "case.json"}) fs::remove(dir / f, ec);
  fs::remove_all(dir / "analysis", ec);
}

}  // namespace

CaseOutcome run_case(const formats::CaseSpec& spec, const fs::path& dir, const CaseRunOptions& o) {
  // Inputs first: a bad case fails before the folder is touched.
  const SpreadingCase c = spreading_case_of(spec);
  Scene scene = build_spreading_scene(c);
  if (o.threads > 0) scene.run.threads = o.threads;

  schema::require_output_folder(dir, "write the case");
  if (o.overwrite) remove_case_files(dir);

  formats::CaseRecord rec;
  if (const auto old = formats::read_case_record(dir)) {
    if (!(old->spec == spec)) {
      throw IoError((dir / "case.json").string() + ": the folder holds another case (" + formats::case_name(old->spec) +
                    ", preset " + old->spec.preset + "); pass --overwrite to replace it, or choose another --out");
    }
    rec = *old;
  } else {
    std::error_code e2;
    if (fs::exists(dir / "run.h5", e2))
      throw IoError((dir / "run.h5").string() + ": exists without case.json; pass --overwrite to replace it");
  }
  rec.spec = spec;
  rec.d90 = heap_d90(c);
  rec.failed = false;
  rec.error.reset();
  ++rec.attempts;
  formats::write_case_record(dir, rec);

  CaseOutcome out;
  try {
    const fs::path dump = dir / "run.h5";
    if (rec.state != "simulated" && rec.state != "analysed" && rec.state != "done") {
      DumpRunRequest rq;
      rq.out = dump.string();
      rq.progress = o.progress;
      rq.spreading = c;
      rq.resume_command = run_command_for(spec, dir);
      std::error_code e3;
      // A dump with a checkpoint is continued; one stopped before its first frame starts over.
      rq.resume = fs::exists(dump, e3) && fs::exists(dir / "run.h5.checkpoint", e3);
      rq.overwrite = !rq.resume;
      const auto t0 = std::chrono::steady_clock::now();
      const bool finished = run_scene_to_dump(scene, rq);
      rec.simulate_seconds = (rq.resume ? rec.simulate_seconds : 0.0) + seconds_since(t0);
      if (!finished) {
        formats::write_case_record(dir, rec);
        out.record = rec;
        out.interrupted = true;
        return out;
      }
      rec.state = "simulated";
      formats::write_case_record(dir, rec);
    }
    if (rec.state == "simulated") {
      const auto t0 = std::chrono::steady_clock::now();
      pipeline::OutputOptions opt;
      opt.invocation = {{"command", run_command_for(spec, dir)}};
      pipeline::analyse_to_directory(dump.string(), dir / "analysis", pipeline::AnalysisParams{}, opt);
      rec.analyse_seconds = seconds_since(t0);
      rec.state = "analysed";
      formats::write_case_record(dir, rec);
    }
    if (rec.state == "analysed") {
      report::write_case_report(dir);
      rec.state = "done";
      formats::write_case_record(dir, rec);
    }
  } catch (const std::exception& e) {
    rec.failed = true;
    rec.error = e.what();
    formats::write_case_record(dir, rec);
    throw;
  }
  out.record = rec;
  return out;
}

void print_case_headline(const formats::CaseRecord& r, const fs::path& dir) {
  const nlohmann::json s = report::read_summary(dir);
  std::printf("\njamscope: case %s done\n", formats::case_name(r.spec).c_str());
  for (const auto& [k, v] : report::headline(r, s)) std::printf("  %-32s %s\n", k.c_str(), v.c_str());
  std::printf("  report: %s\n", (dir / "report.html").string().c_str());
}

}  // namespace jam::app
