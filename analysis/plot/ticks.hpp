#pragma once
// Axis ticks a person reads at a glance: steps of 1, 2, 2.5 or 5 times a power
// of ten, labels with just enough decimals to tell neighbouring ticks apart.
// Pure arithmetic, no drawing, so the choices are testable on their own.
#include <string>
#include <vector>

namespace jam::plot {

// The nice step for about `target` intervals over `range` (> 0): the smallest
// of {1, 2, 2.5, 5, 10} x 10^k that is >= range / target.
double nice_step(double range, int target = 6);

// Multiples of nice_step(hi - lo, target) inside [lo, hi] (both ends
// inclusive, within a 1e-9 step tolerance). Each tick is k * step computed
// from its integer k, so ticks do not accumulate rounding error, and -0 is
// written as 0. A degenerate or reversed range is widened around its centre
// first (by 5 % of |lo|, or by 0.5 when lo is 0), so it still gets ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// A tick label: fixed notation with the decimals the step needs (step 0.25 ->
// two, step 5 -> none), or scientific notation with three significant digits
// when the ticks would need more than 6 decimals or 7 integer digits (the
// caller is expected to choose units that avoid that).
std::string format_tick(double value, double step);

}  // namespace jam::plot
