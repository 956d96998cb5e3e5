// jamscope study: the paper's matrix of cases (gaps x bases x seeds) and its report.
#include <charconv>
#include <cstdio>
#include <memory>
#include <sstream>

#include "apps/child_jobs.hpp"
#include "apps/commands.hpp"
#include "apps/study_reanalyse.hpp"
#include "apps/study_runner.hpp"
#include "sim/schema/errors.hpp"

namespace jam::app {

namespace {

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

template <class T>
std::vector<T> numbers(const std::string& text, const char* option) {
  std::vector<T> out;
  for (const auto& s : split(text)) {
    T v{};
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      throw ConfigError("command line", option, "expected a comma-separated list of numbers, got '" + s + "'");
    out.push_back(v);
  }
  return out;
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("study", "A matrix of spreading cases (gaps x bases x seeds), run and reported together");
  cmd->footer(
      "Examples:\n"
      "  jamscope study --preset smoke --gaps 300e-6,600e-6 --bases rough,smooth --out study1\n"
      "  jamscope study --preset quick --gaps-d90 1.5,2,2.5,3 --bases rough,smooth --jobs 2 --out paper-matrix\n"
      "  jamscope study --study study.toml --out study2           (the same keys in a file)\n"
      "  jamscope study --reanalyse paper-matrix                  (analyse the finished cases again, pool, report)\n"
      "  jamscope study --reanalyse paper-matrix --study-scale    (and once more on one noise sigma for all cases)\n"
      "Each case runs in OUT/cases/NAME (run.h5, analysis/, report.html, log.txt) as a child 'jamscope run'.\n"
      "Rerunning the same command skips finished cases and continues interrupted ones from their checkpoint;\n"
      "a failing case is retried once, then reported. OUT/report.html is the study report (figures as in the\n"
      "paper: empty area vs gap, layer PSD per gap, phi vs gap, per case signal, clusters and force over the\n"
      "layer, the paper's claims pooled over the cases as 'jamscope pool' tests them), with OUT/study.json,\n"
      "study.csv, study_events.csv and pooled.json. Study file (TOML):\n"
      "  preset = \"quick\"\n"
      "  gaps_d90 = [1.5, 2.0, 2.5, 3.0]        (or gaps = [300e-6, 600e-6] in metres)\n"
      "  bases = [\"rough\", \"smooth\"]\n"
      "  seeds = [1, 2]\n"
      "  jobs = 2\n"
      "  [set]\n"
      "  spread_length = 4e-3\n"
      "The command line wins over the file. All values SI (m, s).");
  auto study_file = std::make_shared<std::string>();
  auto preset = std::make_shared<std::string>();
  auto gaps = std::make_shared<std::string>();
  auto gaps_d90 = std::make_shared<std::string>();
  auto bases = std::make_shared<std::string>();
  auto seeds = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(0);
  auto threads = std::make_shared<int>(0);
  auto retries = std::make_shared<int>(-1);
  auto title = std::make_shared<std::string>();
  auto measured = std::make_shared<std::string>();
  cmd->add_option("--study", *study_file, "study file (TOML)")->check(CLI::ExistingFile);
  cmd->add_option("--preset", *preset, "spreading case preset: smoke, quick or paper (default smoke)");
  auto* g = cmd->add_option("--gaps", *gaps, "gap heights [m], comma-separated");
  cmd->add_option("--gaps-d90", *gaps_d90, "gap heights in D90 of the heap, comma-separated")->excludes(g);
  cmd->add_option("--bases", *bases, "bases, comma-separated: rough, smooth (default both)");
  cmd->add_option("--seeds", *seeds, "heap seeds, comma-separated (default 1); seeds give error bars");
  cmd->add_option("--set", *sets, "override a case value in every case, key=value (SI); repeatable");
  auto reanalyse = std::make_shared<std::string>();
  auto study_scale = std::make_shared<bool>(false);
  auto* out_opt = cmd->add_option("--out", *out, "study folder");
  cmd->add_option("--reanalyse", *reanalyse,
                  "a study folder: analyse its finished cases again with this jamscope, pool and report again "
                  "(resumable; no simulation)")
      ->excludes(out_opt);
  cmd->add_flag("--study-scale", *study_scale,
                "with --reanalyse: also analyse every case on one noise sigma (the median of the cases' own) into "
                "CASE/analysis_study_scale and pool them into DIR/pooled_study_scale");
  cmd->add_option("--jobs", *jobs, "cases run at a time (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--threads", *threads, "OpenMP threads per case (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--retries", *retries, "extra attempts for a failing case (default 1)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--title", *title, "title of the study report");
  cmd->add_option("--measured", *measured,
                  "CSV of empty areas measured on photos (base, gap_height or gap_over_d90, empty_area_fraction or "
                  "layer_image; docs/pipeline.md), drawn beside the cases")
      ->check(CLI::ExistingFile);
  cmd->callback([=] {
    if (!reanalyse->empty()) {
      const ReanalyseOutcome o = reanalyse_study(*reanalyse, self_executable(), ReanalyseOptions{*study_scale});
      char sigma[64] = "";
      if (o.study_noise) std::snprintf(sigma, sizeof sigma, ", study scale sigma %.4g N", *o.study_noise);
      std::printf("jamscope study --reanalyse: %zu cases: %zu analysed, %zu done before, %zu not finished%s\n  report: %s\n",
                  o.cases, o.analysed, o.skipped, o.left_out, sigma, o.report.string().c_str());
      return;
    }
    if (*study_scale) throw ConfigError("command line", "--study-scale", "goes with --reanalyse");
    if (out->empty()) throw ConfigError("command line", "--out", "required (the study folder)");
    StudyPlan p = study_file->empty() ? StudyPlan{} : load_study_file(*study_file);
    if (!preset->empty()) p.preset = *preset;
    if (!gaps->empty()) {
      p.gaps = numbers<double>(*gaps, "--gaps");
      p.gaps_d90.clear();
    }
    if (!gaps_d90->empty()) {
      p.gaps_d90 = numbers<double>(*gaps_d90, "--gaps-d90");
      p.gaps.clear();
    }
    if (!bases->empty()) p.bases = split(*bases);
    if (!seeds->empty()) p.seeds = numbers<std::int64_t>(*seeds, "--seeds");
    for (const auto& s : *sets) p.sets.push_back(s);
    if (*jobs > 0) p.jobs = *jobs;
    if (*threads > 0) p.threads = *threads;
    if (*retries >= 0) p.retries = *retries;
    if (!title->empty()) p.title = *title;
    if (!measured->empty()) p.measured = *measured;
    const StudyOutcome o = run_study(p, *out, self_executable());
    std::printf("jamscope study: %zu of %zu cases done, %zu failed%s\n  report: %s\n", o.done, o.cases, o.failed,
                o.interrupted ? "; interrupted: run the same command again to continue" : "", o.report.string().c_str());
    if (o.interrupted) throw CLI::RuntimeError(130);
    if (o.failed > 0) throw CLI::RuntimeError(1);
  });
}

}  // namespace jam::app
