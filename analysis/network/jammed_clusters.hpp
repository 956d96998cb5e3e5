#pragma once
// Jammed particles under the blade edge (paper section 3.2, Fig. 7): a jam is
// a short, near-vertical force chain of 2-3 particles wedged between the
// blade's bottom edge and the base; in a long jam the same particles stay
// jammed while the small one rolls around the large one.
//
// Method, per contact frame:
//  1. Strong contacts: |normal + tangential force| > threshold. The default
//     threshold is strong_factor * <|f|> over the frame's particle-particle
//     contacts, with strong_factor = 1: Radjai et al. (PRL 80, 61, 1998)
//     split the network at the mean force into a strong sub-network that
//     carries the deviatoric load and a weak one that only props it. Taking
//     the mean from the data makes the split independent of the force scale
//     (a rough base jams ~5x harder than a smooth one, paper Fig. 7).
//     Particle-wall contacts are judged against the same threshold; with no
//     particle-particle contact the mean runs over all contacts.
//  2. Region: a jam sits under the blade edge, so only particles whose centre
//     lies in
//       x in [x_front - thickness - x_margin, x_front + x_margin],
//       z in [z_base - z_margin, z_bottom + z_margin]
//     take part, with x_margin = 2 L, z_margin = 0.5 L and L the largest
//     particle diameter of the frame. The x range is the blade's bottom face
//     plus two particle diameters on either side: room for a 2-3 particle
//     chain that leans out from the edge, while the heap ahead (which pushes
//     the front face and carries strong chains to the base well ahead of
//     the edge) stays out. z_margin = one largest radius above the bottom
//     face admits a particle that touches the blade at its bottom corner from
//     the front; higher particles press on the front face and belong to the
//     heap.
//  3. Graph: in-region particles are nodes, strong particle-particle contacts
//     between them are edges, and strong contacts with the blade and the base
//     are edges to two terminal nodes. A cluster is a connected component of
//     the particle-particle part that has a strong blade contact and a strong
//     base contact (a single particle touching both is a cluster of one).
//  4. Chain: per cluster, the blade -> base path that maximises the weakest
//     contact force along it (widest / bottleneck path: the route that bears
//     the load best); among equally wide paths the one with fewest particles,
//     then the lexicographically smallest id sequence from the blade side, so
//     the result never depends on the order of the contacts in the input.
//     Repeated contacts of one pair (e.g. a particle touching a rough base
//     twice) count as one edge with the largest force.
// The chain is what the paper calls the jammed particles: ids, diameters,
// size ratio and angle are those of the chain; the whole cluster is kept in
// cluster_ids for the curious.
//
// Persistence over the frames of one event: chains are grouped by their
// particle-id sets; a chain joins the group whose reference set (the set of
// the group's first chain) it overlaps best with Jaccard index >= min_jaccard,
// else it starts a group. The default 2/3 lets one particle join or leave a
// 2-3 particle chain (a transient third contact) but not replace one: {a,b}
// vs {a,c} is 1/3, {a,b,c} vs {a,b,d} is 1/2. A group is persistent when it
// is jammed in >= persistent_fraction (0.8) of the event's frames and the
// event has >= min_persistent_frames (2) frames: one snapshot cannot show
// that the same particles stay jammed, and 80 % tolerates a frame or two in
// which a rolling particle briefly loses its strong contact.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "analysis/network/contact_frame.hpp"

namespace jam::network {

// The blade near its edge at the moment of one frame.
struct GapGeometry {
  double gap_height = 0.0;       // [m] blade bottom face above the base top
  double blade_front_x = 0.0;    // [m] x of the blade's front face (it moves +x)
  double blade_bottom_z = 0.0;   // [m] z of the blade's bottom face
  double blade_thickness = 0.0;  // [m] along x; 0 = judge from the front face only

  double base_z() const { return blade_bottom_z - gap_height; }
};

struct JamClusterParams {
  double strong_factor = 1.0;          // threshold = factor * mean particle-particle |f|
  std::optional<double> strong_force;  // [N] absolute threshold; replaces the factor
  std::optional<double> length_scale;  // [m] L of the region; default: largest diameter
  double x_margin = 2.0;               // [L] beyond the blade's faces
  double z_margin = 0.5;               // [L] above the bottom face and below the base top
  std::int64_t blade_id = blade_wall_id;
  std::int64_t base_id = base_wall_id;

  double min_jaccard = 2.0 / 3.0;    // same jam across frames
  double persistent_fraction = 0.8;  // of the event's frames
  std::size_t min_persistent_frames = 2;
};

struct JammedCluster {
  std::vector<std::int64_t> particle_ids;  // the chain, blade side first
  std::vector<double> diameters;           // [m] same order
  std::vector<std::int64_t> cluster_ids;   // every particle of the strong cluster, sorted
  double size_ratio = 1.0;                 // d_max / d_min of the chain
  double largest_to_gap = 0.0;             // d_max / gap_height
  // Angle between the vector from the base contact point to the blade contact
  // point and +z, in [0, 180]; 0 = vertical.
  double angle_from_vertical_deg = 0.0;
  double max_contact_force = 0.0;  // [N] largest |f| along the chain, wall contacts included
  double min_contact_force = 0.0;  // [N] the bottleneck: weakest |f| along the chain
  Vec3 blade_point{};              // [m] contact point of the chain with the blade
  Vec3 base_point{};               // [m] contact point of the chain with the base
  double time = 0.0;               // [s] of the frame this chain was seen in

  // Filled by find_event_clusters; a single frame says persistent = false.
  bool persistent = false;
  std::size_t frames_jammed = 1;  // frames of the event in which this jam was seen
  std::size_t event_frames = 1;   // frames in the event
  // When the jam formed and broke: it was seen from first_seen to last_seen [s], and not
  // in the frames just before (formed_after) and just after (gone_by); nullopt where no
  // frame on that side lacks it. group_event_clusters fills them from the event's frames;
  // follow_jams carries them on through the frames before and after the event. Its lifetime
  // lies between last_seen - first_seen and gone_by - formed_after: tight with dense frames
  // (jam-triggered capture), loose with a frame every 0.5 ms.
  double first_seen = 0.0, last_seen = 0.0;
  std::optional<double> formed_after, gone_by;
};

// The region and threshold as resolved from the data, for a caller to echo.
struct JamClusterSettings {
  double mean_contact_force = 0.0;  // [N]
  double strong_threshold = 0.0;    // [N]
  double length_scale = 0.0;        // [m]
  double x_min = 0.0, x_max = 0.0;  // [m] region of particle centres
  double z_min = 0.0, z_max = 0.0;  // [m]
};

struct FrameJams {
  double time = 0.0;  // [s]
  JamClusterSettings settings;
  std::vector<JammedCluster> clusters;  // primary_first order
};

struct EventJams {
  // One per jam, the primary chain first (primary_first): the jam that held
  // the blade up is the one whose weakest link carried the most, and the
  // chains after it are secondary paths of the same moment.
  std::vector<JammedCluster> clusters;
  std::vector<FrameJams> frames;        // per input frame
  // sighting[f][k]: the index into clusters of the jam that frames[f].clusters[k] belongs to.
  std::vector<std::vector<std::size_t>> sighting;
};

// The index into clusters of the jam seen as the primary chain
// (clusters[0]) of the frame nearest t, among the frames that hold a chain;
// the earlier frame on a tie. nullopt when no frame holds one.
std::optional<std::size_t> chain_nearest(const EventJams& jams, double t);

// Throws std::invalid_argument for a non-positive gap or length scale, a
// negative threshold or margin, and std::out_of_range for a contact whose
// particle is missing from the frame's table.
FrameJams find_jammed_clusters(const ContactFrame& frame, const GapGeometry& geometry,
                               const JamClusterParams& params = {});

// Ranks chains: the larger bottleneck (min_contact_force) first, then the
// fewer particles, then the smaller id sequence - a strict order, so the
// primary chain never depends on the order of the input.
bool primary_first(const JammedCluster& a, const JammedCluster& b);

// All frames of one event with the blade geometry of each (same size; the
// blade moves between frames). Each returned cluster is the tightest
// sighting (largest bottleneck min_contact_force, earliest on ties) of one
// jam, with persistent, frames_jammed and event_frames filled; sorted by
// primary_first.
EventJams find_event_clusters(std::span<const ContactFrame> frames,
                              std::span<const GapGeometry> geometry,
                              const JamClusterParams& params = {});
// The second half of find_event_clusters, on frames already searched one by one with
// find_jammed_clusters (in time order): a caller that streams a long event from a dump
// holds one frame at a time, and gets the same result.
EventJams group_event_clusters(std::vector<FrameJams> frames, const JamClusterParams& params = {});

// Follows the event's jams one frame further out from the event: `frame` lies before the
// event (before = true, frames nearest first) or after it. A jam still being followed
// (following[k]) that is seen in the frame (a chain with Jaccard >= min_jaccard) moves its
// first_seen (last_seen) there; one that is not gets formed_after (gone_by) = the frame's
// time and is no longer followed. Returns true while some jam is still followed. Start with
// following[k] = !formed_after (!gone_by): the jams seen at the event's first (last) frame.
bool follow_jams(std::vector<JammedCluster>& clusters, std::vector<bool>& following, const FrameJams& frame,
                 bool before, const JamClusterParams& params = {});

// |a ∩ b| / |a ∪ b| of two id sets (any order, duplicates ignored); 1 for two
// empty sets.
double jaccard(std::vector<std::int64_t> a, std::vector<std::int64_t> b);

}  // namespace jam::network
