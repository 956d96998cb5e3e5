#pragma once
// The spreading case as a LAMMPS deck (`jamscope export lammps`): the same deposited heap,
// the rough base's caps as frozen particles, the blade as a moving block region, and the
// contact law mapped onto LAMMPS's `pair granular` terms (29 Sep 2021, Debian 20220106).
// Every mapped value and what differs is in `mapping`, which README.txt prints.
//
// What the mapping rests on (read from LAMMPS's src/GRANULAR, docs/lammps.md):
//  - pair jkr: F = 4E*a^3/(3R) - sqrt(16 pi gamma E* a^3), so gamma is half the work of
//    adhesion (jamscope's edem convention); E* = E/(2(1-nu^2)) for an explicit pair_coeff.
//    Mixed pair coefficients lose the 4/3 factor, so every type pair is given explicitly.
//  - damping tsuji: F_d = alpha(e) sqrt(m* 4/3 E* a) v_n, so jamscope's
//    2 sqrt(5/6) beta sqrt(2 E* a m*) is matched exactly by alpha = sqrt(5) |beta|: the deck
//    gives the e whose Tsuji alpha is that value.
//  - mindlin NULL: k_t = 8 G* a as jamscope's S_t; x_gammat = sqrt(S_t/S_n) as jamscope's.
//  - fix wall/gran: E* = E/(2(1-nu)) (not 1-nu^2), its mindlin NULL stiffness is not 8G*,
//    and its jkr detachment distance is wrong (NaN once a contact is stretched): walls get
//    dmt with the same pull-off force and an explicit k_t.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/scene/spreading_case.hpp"

namespace jam {

struct LammpsMappingRow {
  std::string quantity;  // what is mapped
  std::string jamscope;  // its value / law in jamscope
  std::string lammps;    // the LAMMPS term and value written
  std::string differs;   // empty: exact; else what is not the same
};

// File names inside the deck folder (the import finds them through the manifest).
struct LammpsDeckFiles {
  std::string input = "in.jamscope";
  std::string resume_input = "in.resume";      // the same run continued from a restart file
  std::string resume_script = "resume.sh";     // cuts the outputs to the newest restart, runs in.resume
  std::string data = "case.data";
  std::string readme = "README.txt";
  std::string manifest = "jamscope-export.json";
  std::string particles = "particles.dump";
  std::string pairs = "pairs.dump";
  std::string base_caps = "base_caps.dump";        // rough base: the frozen caps (id x y z radius)
  std::string base_contacts = "base_contacts.dump";  // smooth base: fix wall/gran contacts
  std::string blade_contacts = "blade_contacts.dump";
  std::string signals = "signals.txt";
  std::string complete = "run-complete.txt";  // written by the deck's last command
};

struct LammpsDeck {
  LammpsDeckFiles files;
  std::string input, resume_input, resume_script, data, base_caps, readme;  // file contents (base_caps empty: smooth base)
  std::vector<LammpsMappingRow> mapping;
  // Facts the import needs.
  double time_step = 0.0;                // [s]
  std::int64_t steps = 0;                // the one `run`
  std::int64_t contact_every = 0;        // particle, pair and wall dumps [steps]
  std::int64_t signal_every = 0;         // signals table [steps]
  std::int64_t particles = 0;            // LAMMPS ids 1..particles are the heap (jamscope id + 1)
  std::int64_t caps = 0;                 // ids particles+1 .. particles+caps are the base's caps
  double base_roughness_ra = 0.0;        // [m], rough base
  SpreadingLayout layout;
};

// The deck of the case (checked as `simulate` checks it: ConfigError before anything).
// `command` is the export's command line, written into the files' headers.
LammpsDeck make_lammps_deck(const SpreadingCase& c, const std::string& command);

// The restitution coefficient whose LAMMPS Tsuji alpha(e) equals `alpha`
// (alpha(e) = 1.2728 - 4.2783 e + ... + 4.8218 e^6, decreasing on (0, 1]).
// ConfigError when alpha is outside alpha((0, 1]).
double tsuji_restitution_for_alpha(double alpha);
double tsuji_alpha(double e);

}  // namespace jam
