#pragma once
// Is the layer emptier right behind a jammed chain (paper Fig. 8), seen in
// two dimensions? A 2-3 particle chain blocks about 0.3 mm of a 3 mm wide
// gap: its print is a strip, and the width-averaged columns
// (pooled_correlation.hpp) dilute it about tenfold. Here each jam's window is
//   along x: the jam window of `analyse` (footprint or after_peak), whole on
//            the layer, events before constant speed left out;
//   along y: the primary chain's base point -+ half_width (default 1 D90 of
//            the heap), periodic when the layer is; an event without a chain
//            (or a chain without a base point) falls back to the whole width,
//            and the count is reported;
// and emptiness is read from the coverage mask itself (layer_mask.png).
//
// Statistic per case: the mean emptiness of the mask's pixels inside the
// union of the windows minus that outside. Null: the window set shifted
// along x as a whole by a uniform whole number of columns, circularly (the
// windows keep their sizes and their spacing, as the lag scan's shifts do),
// every window's y drawn uniformly (wrapping when periodic, else where it
// fits), and a window that the shift carries over a layer end left out of
// that draw, as a real one is left out: the ends (a full start deposit)
// are inside null windows as rarely as inside real ones. The cases are
// pooled by combine_case_nulls (standardised sum), as the 1D test.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "analysis/pool/pool_inputs.hpp"
#include "analysis/pool/pooled_correlation.hpp"

namespace jam::pool {

// The mask's empty pixels, summed from the origin (a summed-area table), so
// any rectangle's count costs four reads.
struct EmptyField {
  int nx = 0, ny = 0;
  bool periodic_y = false;
  std::vector<std::uint32_t> sat;  // (ny + 1) rows of (nx + 1): empty pixels in [0, i) x [0, j)
  std::uint64_t total = 0;

  // empty: ny rows of nx, 1 where the base shows. Throws std::invalid_argument for a mis-sized mask.
  static EmptyField from_empty(int nx, int ny, bool periodic_y, const std::vector<std::uint8_t>& empty);
  std::uint64_t count(int i0, int i1, int j0, int j1) const;  // [i0, i1) x [j0, j1), inside the image
  std::uint64_t pixels() const { return static_cast<std::uint64_t>(nx) * static_cast<std::uint64_t>(ny); }
};

// Columns [i0, i0 + cols) and rows [j0, j0 + rows), both wrapping on the
// torus of the mask (rows == ny: the whole width; cols == 0: left out).
struct PixelWindow {
  int i0 = 0, cols = 1, j0 = 0, rows = 1;
};

// Mean emptiness inside the union of the windows and outside it; nullopt
// when the union is empty or covers every pixel.
std::optional<std::pair<double, double>> inside_outside_2d(const EmptyField& f, std::span<const PixelWindow> windows);

// One draw of the null into `out` (same size as `observed`).
void place_null_2d(const EmptyField& f, std::span<const PixelWindow> observed, std::vector<PixelWindow>& out,
                   std::mt19937_64& rng);

// The observed contrast and `permutations` null draws, finished by
// finish_case_null; nullopt (with a note) when there is nothing to compare.
std::optional<CaseNull> pixel_case_null(const EmptyField& f, const std::vector<PixelWindow>& windows,
                                        std::size_t permutations, std::mt19937_64& rng, const std::string& name,
                                        const std::string& base, std::vector<std::string>& notes);

struct Windows2DParams {
  jam_layer::WindowMode mode = jam_layer::WindowMode::footprint;
  std::optional<double> after_peak_window;  // [m] as CorrelationParams
  std::optional<double> half_width;         // [m] default 1 D90 of the heap (else the case's d90)
  std::size_t permutations = 9999;
  std::uint64_t seed = 1;
};

struct CaseWindows2D {
  std::vector<PixelWindow> windows;
  std::vector<std::size_t> events;  // index into PoolCase::events, per window
  std::size_t whole_width = 0;      // windows without a chain's base point: the whole width
  double half_width = 0.0;          // [m] used
};

// The case's windows on its mask (nx x ny pixels of dx x dy from x_min, y_min).
CaseWindows2D case_windows_2d(const PoolCase& c, const Windows2DParams& p);

// The case's layer_mask.png as emptiness (1 where the base shows, ny rows
// of mask_nx), and as an EmptyField; both throw jam::IoError naming the file.
std::vector<std::uint8_t> case_empty_mask(const PoolCase& c);
EmptyField case_empty_field(const PoolCase& c);

struct JamLayerPool2D {
  JamLayerPool pool;
  std::size_t whole_width_windows = 0;  // of all windows tested, those that fell back to the whole width
  std::size_t windows = 0;
  std::optional<double> half_width;     // [m] asked; nullopt: 1 D90 per case
};

JamLayerPool2D pool_jam_layer_2d(const std::vector<const PoolCase*>& cases, const Windows2DParams& p,
                                 std::vector<std::string>& notes);

}  // namespace jam::pool
