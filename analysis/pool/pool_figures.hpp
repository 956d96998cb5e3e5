#pragma once
// The figures of the pooled results (pooled.html and the study report):
//   effect_figure     per case and pooled, the empty fraction inside the jam
//                     windows minus elsewhere, with the 95 % interval per base
//   lag_figure        the pooled lag scan with its permutation band
//   stability_figure  size ratio of the primary chain against the duration,
//                     coloured by class (paper Fig. 7's claim)
//   sizes_figure      heap, layer and jam shares per size class (Fig. 4's)
//   survival_figure   ln S(t) of the jam durations per base, with the
//                     exponential fits above the floor
//   gap_figure        jam frequency, patch probability, mean patch length and
//                     Laguerre packing against gap/D90, per base
// Labels in um, mm, ms and percentage points; the results stay SI.
#include "analysis/plot/figure.hpp"
#include "analysis/pool/pooled.hpp"

namespace jam::pool {

plot::Figure effect_figure(const PooledResult& r, int width = 1100);
plot::Figure lag_figure(const PooledResult& r, int width = 1100);
plot::Figure stability_figure(const PooledResult& r, int width = 1100);
plot::Figure sizes_figure(const PooledResult& r, int width = 1100);
// Detection rate of planted strips against their depth, one line per number of cases (the power section).
plot::Figure power_figure(const PooledResult& r, int width = 1100);
plot::Figure survival_figure(const PooledResult& r, int width = 1100);
plot::Figure gap_figure(const PooledResult& r, int width = 1100);

}  // namespace jam::pool
