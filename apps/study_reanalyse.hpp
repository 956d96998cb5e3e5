#pragma once
// `jamscope study --reanalyse DIR`: the finished cases of a study analysed
// again with this jamscope's analysis (their dumps are not touched), their
// case reports redrawn, and the study pooled and reported again. Needed
// whenever the analysis changes what a conclusion rests on (a window rule,
// a new output such as layer_mask.png), so that old and new verdicts can be
// put side by side on the same simulations.
//   - resumable: DIR/reanalyse.json records which cases this jamscope has
//     done (by the executable's size and time); a rerun skips them, and a new
//     jamscope starts over;
//   - study_scale: each case also analysed into CASE/analysis_study_scale
//     with one noise sigma for every case, the median over the cases of
//     their own signal-scale sigma (parameters.resolved.noise): the paper
//     compares cases on one force scale. Pooled into DIR/pooled_study_scale/.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace jam::app {

struct ReanalyseOptions {
  bool study_scale = false;
};

struct ReanalyseOutcome {
  std::size_t cases = 0, analysed = 0, skipped = 0, left_out = 0;
  std::optional<double> study_noise;  // [N]
  std::filesystem::path report;
};

// `self`: the jamscope executable (its size and time identify the analysis).
// Throws jam::IoError for a folder that is no study (no cases/), naming it.
ReanalyseOutcome reanalyse_study(const std::filesystem::path& dir, const std::string& self,
                                 const ReanalyseOptions& options);

}  // namespace jam::app
