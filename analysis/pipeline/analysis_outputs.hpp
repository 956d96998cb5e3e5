#pragma once
// What `jamscope analyse DUMP --out DIR` writes (../shared/docs/analysis-outputs.md):
//   DIR/summary.json  schema "jamscope.summary/1": every key of the document,
//                     null where the dump lacks the data (the reason in
//                     "notes"), the parameters used under "parameters";
//   DIR/events.csv    one row per jamming event;
//   DIR/clusters.csv  one row per particle of each jammed cluster (the
//                     primary chain of each event is cluster 0);
//   DIR/signal.csv    the analysed signal, its baseline and the blade's
//                     front face at each sample (what `jamscope pool` lays
//                     over the layer);
//   DIR/signal.png    the force signal with its baseline, the events shaded
//                     by class and the peaks marked (mN, s and ms);
//   DIR/patches.csv, DIR/layer_profile.csv, DIR/layer_columns.csv,
//   DIR/size_classes.csv, DIR/layer_mask.png (the coverage mask itself,
//                     layer/coverage_png.hpp)
//                     the layer's empty patches, its profile along x (bins
//                     and image columns) and its sizes against the heap's
//                     (analysis/layer);
//   DIR/layer.png     the top view coloured by diameter (paper Fig. 2),
//   DIR/patches.png   the empty-patch map and the empty-fraction profile,
//   DIR/layer_strip.png  the force over the layer with the jams boxed
//                     (paper Fig. 8);
//   DIR/clusters.png  jammed chains of the strongest events from the side
//                     (paper Fig. 7).
// SI units in every file; only the figure's labels use mN and ms.
//
// All files are first written to temporaries in DIR and then renamed into
// place, summary.json last: a run that fails leaves no new summary.json (and
// no partial file of any name), and one that succeeds replaces the whole set.
//
// The "parameters" section is also the layout of the analyse config (TOML:
// top-level `signal`, tables [events], [clusters], [layer] and [correlation]):
// analysis_params.hpp holds the one registry of those keys.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "analysis/jamming/cluster_view.hpp"
#include "analysis/jamming/jamming_analysis.hpp"
#include "analysis/jam_layer/jam_layer_correlation.hpp"
#include "analysis/jam_layer/jam_placement.hpp"
#include "analysis/layer/layer_analysis.hpp"
#include "analysis/pipeline/analysis_params.hpp"
#include "analysis/plot/figure.hpp"

namespace jam::pipeline {

struct OutputOptions {
  // Echoed as parameters.invocation (the CLI puts the config file and the
  // command-line options there); null leaves the key out.
  nlohmann::json invocation = nullptr;
  bool plot = true;
  int plot_width = 1200;  // [px]
  int plot_height = 900;  // [px]
};

struct OutputFiles {
  std::filesystem::path summary, events, clusters;
  std::filesystem::path signal_table;  // empty without a signal
  std::filesystem::path signal_plot;  // empty when no plot was drawn (no signal)
  // Empty without a layer analysis (no particle frame, no region).
  std::filesystem::path patches, layer_profile, layer_columns, size_classes, layer_mask, layer_plot, patches_plot, layer_render;
  // Empty without the layer measures (no diameter to size them by).
  std::filesystem::path packing, surface_profile, depth_spectrum, segregation, class_ratio, laguerre, quality_plot;
  std::filesystem::path strip_plot;  // also empty without a signal or blade path
  std::filesystem::path cluster_plot;  // empty without jammed clusters to draw
};

// The layer beside the jams: the layer analysis, each jam placed on it, and
// the test of whether the layer is emptier after jams.
struct LayerResults {
  bool analysed = false;  // false: not run (summary notes say so)
  std::optional<layer::LayerAnalysis> layer;
  std::vector<jam_layer::PlacedJam> jams;
  std::optional<jam_layer::JamLayerCorrelation> correlation;
  std::vector<std::string> notes;
  // What it ran with (summary.json echoes them beside the jamming parameters).
  layer::LayerParams layer_params;
  jam_layer::CorrelationParams correlation_params;
};

// Runs layer::analyse_layer with params.layer and, when the jamming analysis
// found events, places them and correlates (params.correlation). Throws what
// analyse_layer throws (bad particles, a region asked outside the domain).
LayerResults analyse_layer_results(const dump::Dump& dump, const jamming::JammingAnalysis& a,
                                   const AnalysisParams& params);

nlohmann::json summary_json(const jamming::JammingAnalysis& a, const LayerResults& layer,
                            const OutputOptions& options = {});
std::string events_csv(const jamming::JammingAnalysis& a);
std::string clusters_csv(const jamming::JammingAnalysis& a);
// time, force, baseline, blade_front_x (empty without a blade path), SI.
std::string signal_csv(const jamming::JammingAnalysis& a);
// Needs a.signal_available. Panels: the whole signal (s), then zooms on the
// longest event and on the strongest short one (ms).
plot::Figure signal_figure(const jamming::JammingAnalysis& a, int width = 1200, int height = 900);

// Creates DIR when needed. Throws jam::IoError naming the file that could not
// be written; nothing of this run is left in DIR then.
// views: the side views of jammed clusters for DIR/clusters.png (paper Fig. 7).
OutputFiles write_outputs(const jamming::JammingAnalysis& a, const LayerResults& layer,
                          const std::filesystem::path& dir, const OutputOptions& options = {},
                          const std::vector<jamming::ClusterView>& views = {});

struct AnalyseRun {
  jamming::JammingAnalysis analysis;
  LayerResults layer;
  std::vector<jamming::ClusterView> cluster_views;
  OutputFiles files;
  double read_and_analyse_seconds = 0.0;  // open_dump + analyse_jamming + the layer
  double write_seconds = 0.0;             // write_outputs
};

// open_dump, analyse_jamming, analyse_layer_results, write_outputs: the whole command. Every problem
// with the input is a jam::IoError naming the file and the dataset, raised
// before anything is written.
AnalyseRun analyse_to_directory(const std::string& dump_path, const std::filesystem::path& dir,
                                const AnalysisParams& params, const OutputOptions& options = {});

}  // namespace jam::pipeline
