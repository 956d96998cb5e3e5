// jamscope pool: the paper's claims tested over many analysed cases.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/report/pool_report.hpp"
#include "apps/commands.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/output_folder.hpp"

namespace jam::app {

namespace fs = std::filesystem;

namespace {

struct PoolOptions {
  std::vector<std::string> dirs;
  std::string out;
  std::string window_mode = std::string(jam_layer::to_string(jam_layer::CorrelationParams{}.mode));
  std::string title = "jamscope pooled results";
  pool::PoolParams params;
  double after_peak_window = 0.0;
  double lag_bin = 0.0;
  double half_width = 0.0;
  std::string measured;
};

}  // namespace

void add_pool_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("pool", "Test the paper's claims over many analysed cases: jams and empty patches, "
                                         "lag scan, chain stability, the sizes that jam, the regime of each case");
  cmd->footer(
      "Examples:\n"
      "  jamscope pool matrix --out matrix-pooled             (a study folder: all its cases)\n"
      "  jamscope pool run1/analysis run2 run3 --out pooled     (analysis or case folders)\n"
      "  jamscope pool matrix --window-mode after_peak --permutations 99999 --out pooled-after-peak\n"
      "  jamscope pool matrix --power-cases 8,16,40 --power-depths 0.1,0.25,0.5 --out pooled-power\n"
      "  jamscope pool matrix --measured photos.csv --out pooled   (with empty areas measured on photos)\n"
      "Each DIR is an analysis folder of 'jamscope analyse' (summary.json, signal.csv, layer_columns.csv,\n"
      "layer_mask.png), a case "
      "folder of 'jamscope run' or a study folder. Writes OUT/pooled.json (schema jamscope.pooled/1: correlation (2D),\n"
      "correlation_width_averaged, power, lag_scan, stability, large_particles, regime, jam_rate, verdicts with raw\n"
      "and Holm-adjusted p) and OUT/pooled.html (figures embedded).\n"
      "A case that cannot be used is left out with a note; fewer than 2 usable cases is an error. All values SI.");
  auto o = std::make_shared<PoolOptions>();
  cmd->add_option("dirs", o->dirs, "analysis, case or study folders")->required();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--window-mode", o->window_mode,
                  "jam window: footprint ([x_front(t_start) - th, x_front(t_end)]) or after_peak ([x_layer, x_layer + w])")
      ->check(CLI::IsMember({"footprint", "after_peak"}))
      ->capture_default_str();
  cmd->add_option("--jam-window", o->after_peak_window, "after_peak: least window w [m] (default 2 D90 of the heap)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--permutations", o->params.correlation.permutations,
                  "random placements of the jam windows per case")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--lag-permutations", o->params.lag.permutations, "circular shifts for the lag scan's band")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-lag", o->params.lag.max_lag, "lag scan range, +- [m]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--lag-bin", o->lag_bin, "bin of the lag scan [m] (default heap D50 / 4)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->params.seed, "seed of every permutation")->capture_default_str();
  cmd->add_option("--alpha", o->params.alpha, "level of the verdicts")->check(CLI::Range(1e-6, 0.5))->capture_default_str();
  cmd->add_option("--front-length", o->params.regime.front_length, "regime: length of the layer's start [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--slip-max-coverage", o->params.regime.slip_max_coverage, "regime: full slip below this coverage")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--free-min-coverage", o->params.regime.free_min_coverage, "regime: free flow from this coverage")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--half-width", o->half_width,
                  "2D jam windows: half-width along y about the primary chain's base point [m] (default 1 D90 of "
                  "the heap)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--power-depths", o->params.power.depths,
                  "power curve: shares of the cover removed in the jam windows, each in (0, 1], comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--power-resamples", o->params.power.resamples, "power curve: draws of cases per point")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--power-permutations", o->params.power.permutations,
                  "power curve: null placements per case and depth")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--power-cases", o->params.power.case_counts,
                  "power curve: numbers of cases to draw, comma-separated (default half, once, twice and four times "
                  "the given)")
      ->delimiter(',');
  cmd->add_option("--survival-floor", o->params.survival.floor,
                  "jam survival: fit durations at or above this [s] (the confirmatory 1 ms of docs/pipeline.md)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("!--no-power", o->params.power_curve, "skip the power curve");
  cmd->add_option("--title", o->title, "title of pooled.html")->capture_default_str();
  cmd->add_option("--measured", o->measured,
                  "CSV of empty areas measured on photos (base, gap_height or gap_over_d90, empty_area_fraction or "
                  "layer_image; docs/pipeline.md), drawn beside the cases in the empty-area figure")
      ->check(CLI::ExistingFile);
  cmd->callback([o] {
    pool::PoolParams p = o->params;
    p.correlation.mode = jam_layer::parse_window_mode(o->window_mode);
    if (o->after_peak_window > 0.0) p.correlation.after_peak_window = o->after_peak_window;
    if (o->lag_bin > 0.0) p.lag.bin = o->lag_bin;
    if (o->half_width > 0.0) p.half_width = o->half_width;
    p.power.seed = p.seed + 2;
    p.correlation.seed = p.seed;
    p.lag.seed = p.seed + 1;
    if (const auto problems = pool::check_pool_params(p); !problems.empty()) {
      const std::string& first = problems.front();
      const std::size_t colon = first.find(": ");
      throw ConfigError("command line", first.substr(0, colon), first.substr(colon + 2));
    }
    std::vector<fs::path> dirs(o->dirs.begin(), o->dirs.end());
    const std::vector<report::MeasuredLayer> measured =
        o->measured.empty() ? std::vector<report::MeasuredLayer>{} : report::read_measured_layers(o->measured);
    schema::require_output_folder(o->out, "write the pooled results");
    const pool::PoolInputs in = pool::read_pool_inputs(dirs);
    for (const std::string& n : in.notes) std::fprintf(stderr, "jamscope pool: note: %s\n", n.c_str());
    const pool::PooledResult r = pool::pool_cases(in, p);
    const report::PoolFiles f = report::write_pool_outputs(o->out, r, o->title, measured);
    std::printf("jamscope pool: %zu cases\n", r.cases.size());
    for (const pool::Verdict& v : r.verdicts) {
      char p_text[32] = "-", q_text[32] = "-";
      if (v.p_value) std::snprintf(p_text, sizeof p_text, "%.3g", *v.p_value);
      if (v.p_adjusted) std::snprintf(q_text, sizeof q_text, "%.3g", *v.p_adjusted);
      std::printf("  %-14s p %-9s Holm %-9s %2zu cases  %s\n", v.verdict.c_str(), p_text, q_text, v.cases,
                  v.claim.c_str());
    }
    std::printf("wrote %s and %s\n", f.json.string().c_str(), f.html.string().c_str());
  });
}

}  // namespace jam::app
