#pragma once
// The flow regime of one spreading case, from what its analysis measured.
// The paper (section 3.1, after Nan et al.'s regime map) names three: full
// slip (the heap slides over the base and deposits almost nothing; "the
// scattered particles on the far left of the base are due to the
// destabilisation effect of the initially sudden moving of blade"), jamming
// (a layer forms but jams at the gap leave empty patches) and free flow.
//
// The rule, on measured quantities only:
//   coverage    c  = 1 - layer.empty_area_fraction
//   front share f  = the layer's particle volume on its first front_length
//                    (2 mm) over its whole volume (layer_profile.csv)
//   uniform     u  = front_length / L, the share of a uniform layer
//   jams        n  = events at constant speed (not before_constant_speed)
//                    whose footprint (else x_layer) lies on the layer
//   full slip        c < slip_max_coverage (0.5) and f >= min(2u, (1+u)/2):
//                    little is deposited, and what is lies at the start;
//   free flow        otherwise, when c >= free_min_coverage (0.9) or n = 0;
//   jamming-limited  otherwise: a layer with >= 10 % of it empty and jams;
//   unknown          not full slip, < 90 % covered, and the jams cannot be
//                    counted (no signal, or events without a place).
// A layer with nothing deposited is full slip.
// (1+u)/2 keeps the front test possible on short layers, where 2u >= 1.
// The thresholds are parameters, echoed with every verdict.
#include <cstddef>
#include <string>

#include "analysis/pool/pool_inputs.hpp"

namespace jam::pool {

struct RegimeParams {
  double front_length = 2e-3;       // [m]
  double slip_max_coverage = 0.5;
  double free_min_coverage = 0.9;
};

struct CaseRegime {
  std::string name, base;
  double gap_over_d90 = 0.0;  // NaN when unknown
  std::string regime;         // "full slip" | "jamming-limited" | "free flow" | "unknown"
  double coverage = 0.0, front_share = 0.0, front_threshold = 0.0;
  std::size_t jams_on_layer = 0, long_jams_on_layer = 0;
  double jam_rate = 0.0;  // [m-1] jams per length of layer; NaN when the jams cannot be counted
  std::string reason;     // the numbers that decided it
};

CaseRegime case_regime(const PoolCase& c, const RegimeParams& p);

}  // namespace jam::pool
