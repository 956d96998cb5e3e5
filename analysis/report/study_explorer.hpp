#pragma once
// The interactive figure of the study report (issue 15): the empty area of every case
// against gap / D90 per base, each seed a point that links to its case report, the mean
// +- sd of each (gap, base), the paper's Fig. 3 values and the empty areas measured on
// photos (analysis/report/measured_layers.hpp). Hovering a point shows its numbers.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/report/measured_layers.hpp"

namespace jam::report {

struct StudyPoint {
  std::string base, name, href;  // href: the case's report.html, relative to the study report
  int seed = 0;
  double x = 0.0;                // gap / D90, or the gap in um when a D90 is missing
  double gap_height = 0.0;       // [m]
  double empty = 0.0, empty_exact = 0.0;  // [0..1]; exact NaN when unknown
  double phi = 0.0;              // [m]; NaN when unknown
  long particles = -1, short_jams = -1, long_jams = -1;
};

nlohmann::json study_explorer_spec(const std::vector<StudyPoint>& cases, const std::vector<MeasuredPoint>& measured,
                                   bool in_d90);

}  // namespace jam::report
