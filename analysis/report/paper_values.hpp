#pragma once
// The paper's Fig. 3 (Xu, Ge & Nan): the empty area of the layer against gap / D90. Rough
// base 60 % at 1.5 D90 and 16 % at 3.0 D90; smooth base about 100 % at 1.5 and 2.0 D90 and
// below 50 % at 2.5 and 3.0 D90 (an upper bound, read off the figure).
#include <string>
#include <vector>

namespace jam::report {

struct PaperEmptyArea {
  std::string base;      // "rough" or "smooth"
  double gap_over_d90;
  double empty_percent;
  bool upper_bound;      // the paper says "below this"
};

inline const std::vector<PaperEmptyArea>& paper_fig3() {
  static const std::vector<PaperEmptyArea> v{{"rough", 1.5, 60.0, false},  {"rough", 3.0, 16.0, false},
                                             {"smooth", 1.5, 100.0, false}, {"smooth", 2.0, 100.0, false},
                                             {"smooth", 2.5, 50.0, true},   {"smooth", 3.0, 50.0, true}};
  return v;
}

}  // namespace jam::report
