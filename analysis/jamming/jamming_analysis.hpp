#pragma once
// The jamming pipeline of `jamscope analyse` as a library function (paper
// section 3.2): on one opened dump, find the jams in a wall-force signal,
// classify them short or long, place each at the layer position of its peak,
// and name the particles jammed under the blade edge during it.
//
//  1. Signal: the push of the particles on a wall, positive under load.
//     The schema stores the force *of the particles on* the wall. The heap
//     presses down on the base, so /timeseries/base_force z is negative under
//     load and base_force_z analyses -F_z; it pushes the blade backwards
//     (against its +x motion), so blade_force x is negative too and
//     blade_force_x analyses -F_x. Either way peaks point up and peak_force
//     is a magnitude [N].
//  2. Events: signal::find_jam_events with params.events (baseline, noise and
//     thresholds from the data unless given; short/long boundary 5 ms).
//  3. x_layer of each event: the blade's rear face at t_peak,
//     x_front(t_peak) - blade_thickness, with x_front from
//     /timeseries/blade_position (same clock as the signal, so no
//     interpolation). Without recorded positions, from /parameters at
//     constant speed: blade_start_x + U (t - motion_start_time), which
//     ignores the acceleration phase after motion_start_time (0.02 s in the
//     paper: x is then ahead by up to U t_acc / 2) - a note says so.
//  4. Jammed clusters: the contact frames whose time lies in
//     [t_start, t_end] of an event, each with the blade geometry at its time
//     (front face and bottom face interpolated from blade_position; gap =
//     blade bottom - base_top_z, else /parameters gap_height), through
//     network::find_event_clusters (strong contacts, blade-to-base chains,
//     persistence across the event's frames).
// Whatever the dump lacks yields empty optionals and a note naming what is
// missing and what it rules out; nothing is guessed.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/dump/dump_reader.hpp"
#include "analysis/network/jammed_clusters.hpp"
#include "analysis/signal/events.hpp"

namespace jam::jamming {

enum class Signal { base_force_z, blade_force_x };

// "base_force_z" / "blade_force_x", the spelling of summary.json and the CLI.
std::string_view to_string(Signal s);
// Throws std::invalid_argument naming the accepted spellings.
Signal parse_signal(std::string_view name);
// The dataset the signal is read from, e.g. "/timeseries/base_force/value".
std::string signal_dataset(Signal s);

struct JammingParams {
  Signal signal = Signal::base_force_z;
  // +1: the dump follows the schema (the force of the particles on the
  // wall); -1: it stores the opposite (the wall's force on the particles, as
  // some codes write it), so the push is +F instead of -F.
  std::int64_t signal_sign = 1;
  // true: a dump without the signal is an error (the user asked for it by
  // name); false: the events are skipped with a note.
  bool require_signal = false;
  // events.long_min_duration is the short/long boundary (default 5 ms).
  signal::JamEventParams events;
  network::JamClusterParams clusters;
};

// The blade where the analysis needs it: recorded samples, or the
// constant-speed path of /parameters.
struct BladePath {
  enum class Source { blade_position, parameters };
  Source source = Source::blade_position;
  // Source::blade_position: the samples (time strictly increasing).
  std::vector<double> time;             // [s]
  std::vector<network::Vec3> position;  // [m] (x front face, 0, z bottom face)
  // Source::parameters: x_front = start_x + speed * max(0, t - motion_start).
  double start_x = 0.0;       // [m]
  double speed = 0.0;         // [m s-1]
  double motion_start = 0.0;  // [s]
  double bottom_z = 0.0;      // [m] base_top_z + gap_height

  // Linear interpolation between samples, held constant beyond the ends.
  double front_x(double t) const;
  double bottom_z_at(double t) const;
};

std::string_view to_string(BladePath::Source s);  // "blade_position" | "parameters"

// When the blade reaches its cruising speed: signal::cruise_start on the
// recorded front x, motion_start for the parameters' path (it has no ramp);
// nullopt, with a note, for a recorded path that never runs steadily.
std::optional<double> constant_speed_time(const BladePath& b, std::vector<std::string>& notes);

// From the recorded samples when there are any, else from /parameters when it
// has blade_start_x, blade_speed, motion_start_time, base_top_z and
// gap_height; nullopt otherwise (a note says which values are missing).
std::optional<BladePath> blade_path(const dump::Timeseries* ts, const dump::Parameters& p,
                                    std::vector<std::string>& notes);

struct EventAnalysis {
  signal::JamEvent event;
  std::optional<double> x_layer;  // [m] rear face of the blade at t_peak
  // nullopt: not computed (no contact frames, no geometry); empty: computed,
  // no jam under the blade edge.
  std::optional<std::vector<network::JammedCluster>> clusters;
  // Strong-contact threshold of the frame each cluster was seen in (same
  // order as clusters) [N].
  std::vector<double> cluster_thresholds;
  std::size_t contact_frames = 0;  // contact frames inside [t_start, t_end] that were analysed
  // Index into clusters of the primary chain of the contact frame nearest
  // t_peak (of those with a chain): the jam as it stood at its peak, one
  // sighting per event whatever its length. nullopt: no chain was seen.
  std::optional<std::size_t> peak_chain;
  // The event started before the blade reached its cruising speed (lift or
  // acceleration): x = U t - th does not place it, and it gets no window.
  bool before_constant_speed = false;
};

struct JammingAnalysis {
  std::string input;  // path of the dump
  JammingParams params;
  dump::Parameters case_parameters;
  std::vector<std::string> notes;  // the reader's, then the pipeline's

  bool signal_available = false;  // false: no /timeseries; no events
  std::vector<double> time;       // [s] the signal's clock
  std::vector<double> force;      // [N] the analysed signal (push, positive under load)
  std::vector<double> baseline;   // [N] the baseline the events were found on
  signal::JamEventSettings settings;
  std::vector<EventAnalysis> events;

  std::optional<BladePath::Source> blade_source;  // where x_layer and the geometry came from
  std::optional<BladePath> blade;                 // the path itself (the layer strip plots on it)
  // [s] when the blade reached its cruising speed (signal/constant_speed.hpp
  // on the recorded path; motion_start_time for the parameters' path, which
  // has no ramp); nullopt without a path or when it never cruises.
  std::optional<double> constant_speed_time;
  std::size_t events_before_constant_speed() const;
  bool clusters_computed = false;                 // every event's clusters has a value

  std::size_t count(signal::JamClass c) const;
};

// Throws jam::IoError ("<file>: <dataset>: ...") for a signal that
// require_signal asks for and the dump lacks and for a bad value met while
// reading (NaN/Inf in the signal or in a contact frame); std::invalid_argument
// for out-of-range parameters (check_params). Contact frames that name a
// particle missing from their particle table are left out, with a note.
JammingAnalysis analyse_jamming(const dump::Dump& dump, const JammingParams& params);

// What is wrong with the parameters, as "<key>: <problem>" with the keys of
// summary.json's "parameters" section; empty when they are usable.
std::vector<std::string> check_params(const JammingParams& params);

}  // namespace jam::jamming
