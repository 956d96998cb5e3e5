#pragma once
// Force chains by the stress-based criterion of Peters, Muthuswamy, Wibowo and
// Tordesillas, "Characterization of force chains in granular material",
// Phys. Rev. E 72, 041307 (2005): a force chain is a quasi-linear string of
// highly stressed particles, each passing its load on along its own most
// compressive principal direction.
//
// Per-particle stress (compressive positive):
//   sigma_p = -(1 / V_p) * sym( sum_c f_c (x) l_c ),  V_p = 4/3 pi r^3,
// with f_c the total (normal + tangential) force that contact c exerts on p
// and l_c = x_c - x_p the branch vector from p's centre to the contact point
// (minimum image along periodic axes). A pushing contact has f_c against
// l_c, so f_c . l_c < 0 and the minus sign makes compression positive; the
// symmetric part is taken because contact torques (rolling resistance) make
// the raw sum slightly asymmetric, and only the symmetric part has principal
// directions. Wall contacts load particles like any other contact.
//
// Chains:
//  1. sigma_1(p) = the largest eigenvalue (most compressive principal stress),
//     e_1(p) its unit eigenvector. p is highly stressed when
//     sigma_1(p) > stress_factor * mean of sigma_1 over the particles that
//     have at least one contact (stress_factor = 1, Peters' choice; particles
//     without contacts are not part of the packing that carries the load, and
//     leaving them out keeps the mean independent of how many loose particles
//     the frame's table lists).
//  2. A link is a compressive particle-particle contact between two highly
//     stressed particles whose branch vectors are both within max_angle_deg
//     (45) of their particle's e_1 (either sign): |l . e_1| >= cos(45) |l|.
//     45 deg is Peters' value; it splits the directions evenly between
//     "along" and "across" the principal axis.
//  3. Chains grow greedily from the most stressed particle not yet in a
//     chain (ties by id), in both directions along its e_1: from the current
//     end q, the next particle is the linked one, not yet used, whose branch
//     vector at q is best aligned with e_1(q) (ties by id), on the side of q
//     opposite to the link q arrived by, so a chain never folds back on
//     itself. Chains of >= min_length (3) particles are kept; their
//     particles are not offered to later chains. Particles of a shorter
//     string are released again.
// Deterministic: the result does not depend on the order of contacts or
// particles in the frame (up to the last bits of the stress sums).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/network/contact_frame.hpp"

namespace jam::network {

struct StressChainParams {
  double stress_factor = 1.0;   // highly stressed: sigma_1 > factor * mean sigma_1
  double max_angle_deg = 45.0;  // branch vector vs e_1, per particle of a link
  std::size_t min_length = 3;   // particles
  // Tensile contacts (a stretched JKR neck, f . l > 0) hold particles
  // together but do not carry a compressive chain.
  bool compressive_links_only = true;
};

struct ParticleStress {
  std::int64_t id = 0;
  std::array<double, 9> tensor{};     // [Pa] row-major, symmetric, compressive positive
  std::array<double, 3> principal{};  // [Pa] eigenvalues, ascending (principal[2] = sigma_1)
  Vec3 major_direction{};             // unit e_1, sign fixed: largest-magnitude component > 0
  std::size_t contact_count = 0;

  double major() const { return principal[2]; }
};

struct StressChain {
  std::vector<std::int64_t> particle_ids;  // end to end
  double mean_stress = 0.0;                // [Pa] mean sigma_1 of its particles
  double length = 0.0;                     // [m] sum of the centre-to-centre distances along it

  std::size_t size() const { return particle_ids.size(); }
};

struct StressChains {
  std::vector<ParticleStress> particles;  // every particle with a contact, increasing id
  double mean_major_stress = 0.0;         // [Pa] over those particles
  double threshold = 0.0;                 // [Pa] sigma_1 above which a particle is highly stressed
  std::vector<StressChain> chains;        // in order of their seed's sigma_1, highest first
};

// Stress of every particle that has a contact. Throws std::out_of_range for
// a contact whose particle is missing from the table, std::invalid_argument
// for a particle with a non-positive radius.
std::vector<ParticleStress> particle_stresses(const ContactFrame& frame);

StressChains find_stress_chains(const ContactFrame& frame, const StressChainParams& params = {});

}  // namespace jam::network
