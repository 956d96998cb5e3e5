#pragma once
// The angle of repose of a heap at rest, from its particles alone (docs/calibration.md).
//
// The free surface is the highest particle top (z + r) in each cell of a square grid (the
// bin width), averaged per bin of distance from the heap's axis and per direction:
// azimuthal sectors about a vertical axis for a heap on an open base (a cone), or the two
// sides of a ridge when y is periodic and the heap's upper half fills the box's width (as
// in the spreading scene). The axis goes through the heap's top: the
// volume-weighted centroid of the particles whose tops lie in the highest tenth of the heap.
//
// Each direction's slope is a least-squares line through the bins whose surface lies
// between fit_low and fit_high of the heap height (0.2 .. 0.8 H by default), taken from the
// apex outward and stopped at the first bin below fit_low: the apex, rounded by the last
// particles to arrive, and the toe, where rolling particles spread a thin apron, are left
// out. The angle is the mean over the directions that could be fitted; their spread is
// their sample standard deviation.
//
// The heap is the particles that reach the base through a chain of contacts; grains still
// falling, or left in a funnel above it, are left out and counted.
//
// Never throws for a heap that is merely irregular (a direction that cannot be fitted says
// why); throws jam::Error naming the source for no particles, no base, or a heap too small
// for any direction's window to hold min_bins bins.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/network/contact_frame.hpp"

namespace jam::repose {

using Vec3 = network::Vec3;

struct HeapInput {
  std::string source;  // the file, for messages
  std::vector<Vec3> position;   // [m] particle centres
  std::vector<double> radius;   // [m]
  std::optional<double> base_z;  // [m] top of the base; none: an error (the caller decides)
  std::string base_from;         // where base_z came from, for the output
  double period_y = 0.0;         // [m] > 0: y is periodic (a ridge along y if the heap fills it)
};

struct ReposeParams {
  std::size_t sectors = 8;   // directions about a cone's axis
  double bin_width = 0.0;    // [m] radial bin; 0: twice the median particle diameter
  double fit_low = 0.2;      // fit window, fractions of the heap height
  double fit_high = 0.8;
  std::size_t min_bins = 4;  // fewest bins a direction's window may hold
  double particle_density = 0.0;  // [kg m-3]; 0: bulk density not given
};

struct DirectionFit {
  std::string name;     // "sector 3 (135-180 deg)", "-x", "+x"
  double azimuth = 0.0;  // [rad] the direction's centre, from +x
  // The surface profile: bin centres [m] and the mean over the bin's cells of their
  // highest particle top above the base [m] (NaN where a bin holds no particle), with the
  // particles counted in each bin.
  std::vector<double> r, height;
  std::vector<std::size_t> count;
  bool fitted = false;
  std::string why_not;      // when not fitted
  std::size_t first_bin = 0, bins = 0;  // the fit window: bins first_bin .. first_bin + bins - 1
  double r_min = 0.0, r_max = 0.0;      // [m] its extent (bin centres)
  double slope = 0.0, intercept = 0.0;  // height = intercept + slope r
  double r_squared = 0.0;
  double angle = 0.0;         // [rad] atan(-slope)
  double base_radius = 0.0;   // [m] where the fitted line meets the base
};

struct Repose {
  std::string source;
  std::string geometry;  // "cone" | "ridge"
  double axis_x = 0.0, axis_y = 0.0;  // [m] the apex axis (a ridge: axis_x only)
  double base_z = 0.0;                // [m]
  std::string base_from;
  double heap_height = 0.0;  // [m] highest particle top above the base
  double bin_width = 0.0;    // [m]
  double median_diameter = 0.0;  // [m] by number
  double fit_low = 0.0, fit_high = 0.0;
  std::vector<DirectionFit> directions;
  std::size_t fitted_directions = 0;
  double angle_mean = 0.0;    // [rad] over the fitted directions
  double angle_spread = 0.0;  // [rad] their sample standard deviation (0 with one)
  double angle_sem = 0.0;     // [rad] spread / sqrt(fitted directions)
  double r_squared = 0.0;     // of one line through every fitted direction's window
  double base_radius = 0.0;   // [m] mean of the fitted lines' base radii
  double fit_span_diameters = 0.0;  // median window extent over directions, in median diameters
  std::size_t particle_count = 0;       // particles read
  std::size_t below_base = 0;           // left out: centre below the base
  std::size_t not_connected = 0;        // left out: no chain of contacts to the base
  // Solid fraction of the heap's core: a cylinder (a ridge: a slab) about the axis, of
  // half the base radius, from the base to two median diameters below the fitted surface
  // there; particles counted whole by their centres (the region is many particles across,
  // so the parts cut at its edge balance out on average).
  std::optional<double> solid_fraction;
  std::optional<double> bulk_density;  // [kg m-3] solid_fraction x particle density
  double core_radius = 0.0, core_height = 0.0;  // [m]
  std::size_t core_particles = 0;
  std::vector<std::string> notes;
};

Repose measure_repose(const HeapInput& heap, const ReposeParams& params);

}  // namespace jam::repose
