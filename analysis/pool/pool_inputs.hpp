#pragma once
// What `jamscope pool` reads: the analysis folders of many cases, each as
// `jamscope analyse` wrote it (summary.json, signal.csv, layer_columns.csv,
// layer_profile.csv), flattened into plain per-case data. The pool never
// opens a dump: a study can be pooled from its analysis folders alone, and
// analyses of other codes' dumps pool the same way.
//
// A DIR given to the pool may be
//   - an analysis folder (it holds summary.json),
//   - a case folder of `jamscope run` (DIR/analysis/summary.json),
//   - a study folder (DIR/cases/*/analysis/summary.json, every case),
//   - a folder of such case or analysis folders (DIR/*/summary.json or
//     DIR/*/analysis/summary.json).
// A case that cannot be used is left out with a note naming its folder and
// why: no summary.json, a summary of another schema, no layer. A case with no
// jams, or analysed before signal.csv/layer_columns.csv existed, is kept for
// what it can answer (regime, sizes) and the note says what it is left out of.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace jam::pool {

struct PrimaryChain {
  std::vector<std::int64_t> ids;
  std::vector<double> diameters;  // [m]
  double size_ratio = 1.0;        // d_max / d_min
  double largest_to_gap = 0.0;
  double bottleneck_force = 0.0;  // [N]
  bool persistent = false;
  std::optional<double> base_y;   // [m] y of its contact with the base (summaries before base_point: nullopt)
};

struct PoolEvent {
  std::string jam_class;  // "short" | "long"
  double t_start = 0.0, t_peak = 0.0, t_end = 0.0, duration = 0.0;  // [s]
  double peak_force = 0.0;                                          // [N]
  std::optional<double> x_layer;                                    // [m]
  std::optional<std::pair<double, double>> footprint;               // [m] x_start, x_end
  bool clusters_known = false;                                      // clusters computed
  std::size_t chains = 0;
  // clusters[peak_chain] (the primary chain of the contact frame nearest
  // t_peak) where the summary has it; else the strongest-bottleneck chain.
  std::optional<PrimaryChain> primary;
  bool primary_at_peak = false;  // primary came from peak_chain
  // Started during the blade's lift or acceleration: no window. From the
  // summary, or for older ones from signal.csv's blade path.
  bool before_constant_speed = false;
};

struct SizeClassCount {
  double diameter = 0.0;  // [m]
  std::size_t heap = 0, layer = 0;
};

// The layer-quality measures of the case's summary (layer.measures, layer.patch_statistics);
// each nullopt where the summary has none (older jamscope, or a layer with nothing to
// measure).
struct LayerQuality {
  std::optional<double> packing_mean, packing_cv;     // solid fraction of the cells
  std::optional<double> sa, sq;                       // [m] surface roughness
  std::optional<double> laguerre_mean;                // Laguerre local packing
  std::optional<double> patch_mean_length;            // [m] along x
  std::optional<double> patch_probability_d50;        // P(a patch >= the D50 disc in 1 mm)
};

struct PoolCase {
  std::string name;                // the case's name (case.json), else the folder's
  std::filesystem::path dir;       // the analysis folder
  std::string base = "unknown";    // case.base_type
  std::optional<double> gap, d90, blade_thickness, blade_speed;  // [m], [m s-1]
  std::optional<std::int64_t> seed;

  double x_min = 0.0, x_max = 0.0, width = 0.0;  // [m] the layer region
  double y_min = 0.0;                            // [m]
  bool periodic_y = false;
  std::optional<double> constant_speed_time;     // [s]
  // The jam scale of the case's analysis (summary.json parameters.resolved): its noise
  // sigma [N] and "signal" | "given_sigma" | "absolute" ("" from an older jamscope).
  std::optional<double> noise;
  std::string threshold_scale;
  // layer_mask.png (layer/coverage_png.hpp), read when a test needs it;
  // mask_file empty when the analysis has none (older jamscope).
  std::filesystem::path mask_file;
  int mask_nx = 0, mask_ny = 0;
  double mask_dx = 0.0, mask_dy = 0.0;  // [m]
  double empty_fraction = 0.0;                   // layer.empty_area_fraction
  std::size_t particle_count = 0;
  std::optional<double> heap_d50, heap_d90;  // [m]

  // layer_columns.csv: column centres first_x + i dx; empty when absent.
  double column_first_x = 0.0, column_dx = 0.0;  // [m]
  std::vector<double> column_empty;
  // layer_profile.csv: bins [lo, hi) and particle volume per area [m].
  std::vector<double> bin_lo, bin_hi, bin_volume;
  std::vector<SizeClassCount> classes;
  LayerQuality quality;

  bool signal_available = false;  // jamming.events not null
  std::vector<PoolEvent> events;
  std::size_t events_before_constant_speed() const;
  // signal.csv; front_x NaN where the blade path was unknown. Empty when absent.
  std::vector<double> time, force, baseline, front_x;
  // Problems with layer_columns.csv or signal.csv: the case stays, without that table.
  std::vector<std::string> table_notes;
};

struct PoolInputs {
  std::vector<PoolCase> cases;
  std::vector<std::string> notes;  // one per case left out, or partly left out
};

// Resolves every DIR (see above) and reads each case. Never throws for a bad
// case: it is noted and left out. Throws jam::IoError only for a DIR that
// does not exist.
PoolInputs read_pool_inputs(const std::vector<std::filesystem::path>& dirs);

// One analysis folder. Throws jam::IoError naming the file, the key and what
// was expected.
PoolCase read_pool_case(const std::filesystem::path& analysis_dir, const std::string& name);

}  // namespace jam::pool
