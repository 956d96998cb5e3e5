#include "sim/output/lammps_deck.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "sim/contact/pair_table.hpp"
#include "sim/geometry/box.hpp"
#include "sim/core/world.hpp"
#include "sim/scene/walls.hpp"
#include "sim/schema/errors.hpp"

namespace jam {

namespace {

// Full precision: the deck must rebuild jamscope's numbers, not a rounding of them.
std::string g(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // the shortest text that reads back as v
  return std::string(buf, r.ptr);
}
// Short form for the human-facing tables.
std::string s4(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::int64_t steps_of(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

// The contact coefficients of one LAMMPS granular model, in the order pair_coeff and
// fix wall/gran take them.
struct GranularArgs {
  std::string normal;  // "jkr E e nu gamma" or "dmt E e nu gamma"
  double kt = 0.0;     // tangential stiffness per contact radius; 0: NULL (8 G* from E, nu)
  double x_gammat = 0.0, mu = 0.0;
  double k_roll = 0.0, gamma_roll = 0.0, mu_roll = 0.0;  // k_roll = 0: no rolling model

  std::string text() const {
    std::string t = normal + " tangential mindlin " + (kt > 0.0 ? g(kt) : std::string("NULL")) + " " +
                    g(x_gammat) + " " + g(mu);
    if (k_roll > 0.0) t += " rolling sds " + g(k_roll) + " " + g(gamma_roll) + " " + g(mu_roll);
    return t + " damping tsuji";
  }
};

// A representative contact for the constant SDS rolling coefficients: two particles of
// the heap's median diameter at the JKR zero-load contact radius, where a cohesive bed's
// contacts sit (jamscope's EPSD2 k_r grows with each contact's radius; SDS has one value).
struct RollingRepresentative {
  double radius = 0.0, r_eff = 0.0, a0 = 0.0, k_roll = 0.0, gamma_roll = 0.0;
};

// wall: a particle on a wall (R* = r, I_r = I + m r^2); else two equal particles.
RollingRepresentative rolling_representative(const PairParams& p, double radius, double density, bool wall) {
  RollingRepresentative r;
  r.radius = radius;
  r.r_eff = wall ? radius : 0.5 * radius;
  const double w = p.work_of_adhesion;
  r.a0 = w > 0.0 ? std::cbrt(9.0 * std::numbers::pi * w * r.r_eff * r.r_eff / (2.0 * p.e_star))
                 : 0.01 * r.r_eff;  // Hertz: no zero-load contact; a small overlap instead
  const double s_n = 2.0 * p.e_star * r.a0;
  // jamscope: k_r = f S_n mu_r^2 R*^2 [N m]; LAMMPS's torque stiffness is k_roll R*^2.
  r.k_roll = p.rolling_stiffness_factor * s_n * p.rolling_friction * p.rolling_friction;
  const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double inertia_r = (wall ? 1.0 : 0.5) * 1.4 * m * radius * radius;  // 1/I_r = sum of 1/(I + m r^2)
  const double k_r = r.k_roll * r.r_eff * r.r_eff;
  // jamscope's viscous moment 2 eta sqrt(I_r k_r) w; LAMMPS's is R*^2 gamma_roll w.
  r.gamma_roll = 2.0 * p.rolling_damping * std::sqrt(inertia_r * k_r) / (r.r_eff * r.r_eff);
  return r;
}

std::string base_name(BaseType b) { return b == BaseType::rough ? "rough" : "smooth"; }

}  // namespace

double tsuji_alpha(double e) {
  const double c[] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
  double a = 0.0;
  for (int i = 6; i >= 0; --i) a = a * e + c[i];
  return a;
}

double tsuji_restitution_for_alpha(double alpha) {
  double lo = 1e-6, hi = 1.0;  // alpha(lo) > alpha(hi)
  if (!(alpha <= tsuji_alpha(lo) && alpha >= tsuji_alpha(hi)))
    throw ConfigError("export lammps", "restitution",
                      "the damping needs LAMMPS's Tsuji alpha = " + s4(alpha) + ", outside the range " +
                          s4(tsuji_alpha(hi)) + " .. " + s4(tsuji_alpha(lo)) + " that e in (0, 1] gives");
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

LammpsDeck make_lammps_deck(const SpreadingCase& c, const std::string& command) {
  const Scene scene = build_spreading_scene(c);  // checks the case
  LammpsDeck d;
  d.layout = spreading_layout(c);
  const SpreadingLayout& l = d.layout;
  d.time_step = scene.run.time_step > 0.0 ? scene.run.time_step : scene.run.time_step_fraction * rayleigh_time(scene);
  const double dt = d.time_step;
  d.steps = std::llround(scene.run.duration / dt);
  d.contact_every = steps_of(c.contact_interval, dt);
  d.signal_every = steps_of(c.signal_interval, dt);
  d.particles = static_cast<std::int64_t>(scene.particles.size());

  const PairTable table = build_pair_table(scene);
  // Materials: 0 sand (heap and base), 1 steel (blade).
  const PairParams& pp = table(0, 0);
  const PairParams& pb = table(0, 1);
  const MaterialSpec& sand = scene.materials[0];
  const double nu = sand.poisson_ratio;
  // LAMMPS's gamma is half the work of adhesion (jamscope's edem value), whatever convention
  // turned the case's surface energy into w.
  const double gamma = 0.5 * pp.work_of_adhesion;
  // Tsuji's alpha that makes LAMMPS's damping force jamscope's: alpha = sqrt(5) |beta|.
  const auto tsuji_e = [](const PairParams& p) { return tsuji_restitution_for_alpha(std::sqrt(5.0) * std::abs(p.beta)); };
  const double alpha = std::sqrt(5.0) * std::abs(pp.beta);
  const double e_tsuji = tsuji_e(pp);

  // Particle pairs (and particle-cap pairs: the caps are sand): explicit coefficients.
  GranularArgs pair;
  pair.normal = "jkr " + g(2.0 * (1.0 - nu * nu) * pp.e_star) + " " + g(e_tsuji) + " " + g(nu) + " " + g(gamma);
  pair.x_gammat = pp.tangential_damping_scale;
  pair.mu = pp.friction;
  double median = 0.0;
  {
    std::vector<double> radii;
    for (const auto& p : scene.particles) radii.push_back(p.radius);
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    median = radii[radii.size() / 2];
  }
  const RollingRepresentative rr = rolling_representative(pp, median, sand.density, false);
  if (pp.rolling_friction > 0.0) {
    pair.k_roll = rr.k_roll;
    pair.gamma_roll = rr.gamma_roll;
    pair.mu_roll = pp.rolling_friction;
  }
  // Walls: fix wall/gran's E* is E/(2(1-nu)); dmt with the JKR pull-off force 3 pi gamma R
  // (4 pi gamma' R), and k_t = 8 G* given (its NULL is not 8 G*).
  const auto wall_args = [&](const PairParams& p) {
    GranularArgs wall = pair;
    wall.normal = "dmt " + g(2.0 * (1.0 - nu) * p.e_star) + " " + g(tsuji_e(p)) + " " + g(nu) + " " +
                  g(0.75 * 0.5 * p.work_of_adhesion);
    wall.kt = 8.0 * p.g_star;
    wall.x_gammat = p.tangential_damping_scale;
    wall.mu = p.friction;
    if (p.rolling_friction > 0.0) {
      const RollingRepresentative rw = rolling_representative(p, median, sand.density, true);
      wall.k_roll = rw.k_roll;
      wall.gamma_roll = rw.gamma_roll;
      wall.mu_roll = p.rolling_friction;
    }
    return wall;
  };
  const GranularArgs base_wall = wall_args(pp), blade_wall = wall_args(pb);

  // Caps: jamscope's lattice, those with centres inside LAMMPS's box (read_data refuses others).
  Box box;
  box.lower = scene.domain.lower;
  box.upper = scene.domain.upper;
  std::vector<Vec3> caps;
  if (c.base == BaseType::rough) {
    RoughBase rb = build_rough_base(scene.walls[0], 0, box);
    d.base_roughness_ra = rb.ra;
    for (const Vec3& x : rb.centres)
      if (x.x() >= box.lower.x() && x.x() < box.upper.x()) caps.push_back(x);
    d.caps = static_cast<std::int64_t>(caps.size());
  }
  const bool rough = c.base == BaseType::rough;

  // case.data
  {
    std::ostringstream o;
    o << "LAMMPS data file (atom_style sphere) from " << command << "\n\n"
      << d.particles + d.caps << " atoms\n" << (rough ? 2 : 1) << " atom types\n\n"
      << g(box.lower.x()) << " " << g(box.upper.x()) << " xlo xhi\n"
      << g(box.lower.y()) << " " << g(box.upper.y()) << " ylo yhi\n"
      << g(box.lower.z()) << " " << g(box.upper.z()) << " zlo zhi\n\n"
      << "Atoms # sphere\n\n";
    for (const auto& p : scene.particles)
      o << p.id + 1 << " 1 " << g(2.0 * p.radius) << " " << g(sand.density) << " " << g(p.position.x()) << " "
        << g(p.position.y()) << " " << g(p.position.z()) << "\n";
    for (std::size_t k = 0; k < caps.size(); ++k)
      o << d.particles + 1 + static_cast<std::int64_t>(k) << " 2 " << g(2.0 * c.cap_radius) << " "
        << g(sand.density) << " " << g(caps[k].x()) << " " << g(caps[k].y()) << " " << g(caps[k].z()) << "\n";
    d.data = o.str();
  }
  if (rough) {
    // The caps in dump custom form, so `jamscope import` can place the base contacts.
    std::ostringstream o;
    o << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" << caps.size() << "\nITEM: BOX BOUNDS ff pp ff\n"
      << g(box.lower.x()) << " " << g(box.upper.x()) << "\n" << g(box.lower.y()) << " " << g(box.upper.y())
      << "\n" << g(box.lower.z()) << " " << g(box.upper.z()) << "\nITEM: ATOMS id type x y z vx vy vz radius\n";
    for (std::size_t k = 0; k < caps.size(); ++k)
      o << d.particles + 1 + static_cast<std::int64_t>(k) << " 2 " << g(caps[k].x()) << " " << g(caps[k].y())
        << " " << g(caps[k].z()) << " 0 0 0 " << g(c.cap_radius) << "\n";
    d.base_caps = o.str();
  }

  // in.jamscope
  const LammpsDeckFiles& f = d.files;
  const double skin = 0.5 * [&] {
    double r = 1e300;
    for (const auto& p : scene.particles) r = std::min(r, p.radius);
    return r;
  }();
  const double blade_top = scene.walls[1].upper.z();
  const double accel = c.blade_speed / c.accel_time;
  const std::int64_t frame_every = steps_of(c.frame_interval, dt);
  // Restart files on contact-dump steps, about one per particle frame.
  const std::int64_t restart_every =
      d.contact_every * std::max<std::int64_t>(1, std::llround(static_cast<double>(frame_every) / static_cast<double>(d.contact_every)));
  const auto deck_text = [&](bool resume) {
  const std::string append = resume ? " append yes" : "";
  std::ostringstream in;
  in << "# LAMMPS input written by: " << command << "\n"
     << "# The jamscope spreading case (" << c.preset << " preset, gap " << g(c.gap_height) << " m, " << base_name(c.base)
     << " base, seed " << c.seed << "), SI units. README.txt maps every parameter.\n"
     << (resume ? "# Continues the run of " + f.input + " from a restart file: use ./" + f.resume_script +
                      ", which cuts the outputs back to the restart's step first.\n"
                : "# Run from this folder:  mpirun -np 2 lmp -in " + f.input + "\n")
     << "# Then:                  jamscope import . --out run.h5\n\n"
     << "units           si\natom_style      sphere\natom_modify     map array\n"
     << "boundary        f p f          # x, z bounded: particles that leave are lost (removed); y periodic\n"
     << "newton          off\ncomm_modify     vel yes\n"
     << "processors      * 1 1          # ranks split the spreading direction (fix balance below follows the heap)\n"
     << (resume ? "read_restart    ${restart_file}\n" : "read_data       " + f.data + "\n")
     << "group           grains type 1\n";
  if (rough) in << "group           caps type 2\n";
  in << "neighbor        " << g(skin) << " bin\n"
     << "neigh_modify    delay 0 every 1 check yes" << (rough ? " exclude type 2 2" : "") << "\n\n"
     << "pair_style      granular\n"
     << "pair_coeff      1 1 " << pair.text() << "\n";
  if (rough)
    in << "pair_coeff      1 2 " << pair.text() << "\n"
       << "pair_coeff      2 2 " << pair.text() << "\n"
       << "# The rough base: caps held fixed; fix freeze also makes m* the particle's mass, as a wall's,\n"
       << "# and its global vector is the force of the particles on the base.\n"
       << "fix             base caps freeze\n";
  else
    in << "fix             base grains wall/gran granular " << base_wall.text() << " zplane 0.0 NULL contacts\n";
  in << "\n# The blade: a block, lifted by the gap in lift_time, then accelerated to U over accel_time.\n"
     // LAMMPS's min()/max() reduce vectors; a clamp is written with its comparison operators.
     // Time as step x dt: LAMMPS 2021's read_restart restores the step but sets `time` to 0.
     << "variable        t equal step*" << g(dt) << "\n"
     << "variable        blade_u equal v_t-" << g(l.motion_start_time) << "\n"
     << "variable        blade_s equal v_blade_u*(v_blade_u>0)*(v_blade_u<" << g(c.accel_time) << ")+" << g(c.accel_time)
     << "*(v_blade_u>=" << g(c.accel_time) << ")\n"
     << "variable        blade_dx equal " << g(0.5 * accel) << "*v_blade_s*v_blade_s+" << g(c.blade_speed) << "*(v_t-"
     << g(l.constant_speed_time) << ")*(v_t>" << g(l.constant_speed_time) << ")\n"
     << "variable        blade_q equal (v_t-" << g(l.lift_start_time) << ")/" << g(c.lift_time) << "\n"
     << "variable        blade_dz equal " << g(c.gap_height) << "*(v_blade_q*(v_blade_q>0)*(v_blade_q<1)+(v_blade_q>=1))\n"
     << "region          blade block " << g(l.blade_start_x - c.blade_thickness) << " " << g(l.blade_start_x)
     << " INF INF " << g(0.0) << " " << g(blade_top) << " side out move v_blade_dx NULL v_blade_dz units box\n"
     << "fix             blade grains wall/gran/region granular " << blade_wall.text() << " region blade contacts\n\n"
     << "fix             integrate grains nve/sphere\n"
     << "fix             gravity grains gravity " << g(-scene.run.gravity.z()) << " vector 0 0 -1\n"
     << "fix             balance all balance 1000 1.1 shift x 10 1.05   # the heap moves along x\n"
     << "timestep        " << g(dt) << "\n\n"
     << "# Outputs (jamscope import reads them): particles, contacts and wall contacts every "
     << d.contact_every << " steps, wall signals every " << d.signal_every << " steps.\n"
     << "compute         pairs_id all property/local patom1 patom2 cutoff radius\n"
     << "compute         pairs_f all pair/local fx fy fz p1 p2 p3 p10 p11 p12 cutoff radius\n"
     << "dump            particles grains custom " << d.contact_every << " " << f.particles
     << " id type radius x y z vx vy vz omegax omegay omegaz\n"
     << "dump_modify     particles format float %.10g sort id" << append << "\n"
     << "dump            pairs all local " << d.contact_every << " " << f.pairs
     << " c_pairs_id[1] c_pairs_id[2] c_pairs_f[1] c_pairs_f[2] c_pairs_f[3] c_pairs_f[4] c_pairs_f[5] c_pairs_f[6]"
        " c_pairs_f[7] c_pairs_f[8] c_pairs_f[9]\n"
     << "dump_modify     pairs format float %.10g" << append << "\n"
     << "dump            blade_contacts grains custom " << d.contact_every << " " << f.blade_contacts
     << " id x y z f_blade[1] f_blade[2] f_blade[3] f_blade[4] f_blade[5] f_blade[6] f_blade[7]\n"
     << "dump_modify     blade_contacts format float %.10g thresh f_blade[1] > 0.5" << append << "\n";
  if (!rough)
    in << "dump            base_contacts grains custom " << d.contact_every << " " << f.base_contacts
       << " id x y z f_base[1] f_base[2] f_base[3] f_base[4] f_base[5] f_base[6] f_base[7]\n"
       << "dump_modify     base_contacts format float %.10g thresh f_base[1] > 0.5" << append << "\n";
  in << "compute         blade_f grains reduce sum f_blade[2] f_blade[3] f_blade[4]\n";
  if (!rough) in << "compute         base_f grains reduce sum f_base[2] f_base[3] f_base[4]\n";
  // Forces on the walls: the caps' own (fix freeze) or minus the walls' forces on the particles.
  const std::string bx = rough ? "f_base[1]" : "-c_base_f[1]", by = rough ? "f_base[2]" : "-c_base_f[2]",
                    bz = rough ? "f_base[3]" : "-c_base_f[3]";
  in << "variable        base_fx equal " << bx << "\nvariable        base_fy equal " << by
     << "\nvariable        base_fz equal " << bz << "\n"
     << "variable        blade_fx equal -c_blade_f[1]\nvariable        blade_fy equal -c_blade_f[2]\n"
     << "variable        blade_fz equal -c_blade_f[3]\n"
     << "variable        blade_x equal " << g(l.blade_start_x) << "+v_blade_dx\n"
     << "variable        blade_z equal v_blade_dz\n"
     << "fix             signals all print " << d.signal_every
     << " \"$(step) $(v_t:%.12g) $(v_base_fx:%.10g) $(v_base_fy:%.10g) $(v_base_fz:%.10g) $(v_blade_fx:%.10g)"
        " $(v_blade_fy:%.10g) $(v_blade_fz:%.10g) $(v_blade_x:%.12g) $(v_blade_z:%.12g)\" "
     << (resume ? "append " : "file ") << f.signals << " screen no title \""
     << (resume ? "# resumed from a restart file" : "step time base_fx base_fy base_fz blade_fx blade_fy blade_fz blade_x blade_z")
     << "\"\n\n"
     << "thermo_style    custom step time atoms ke cpu\nthermo_modify   lost ignore norm no\n"
     << "thermo          " << frame_every << "\n"
     << "# One run: fix wall/gran converts its Tsuji coefficient again at every run command.\n"
     << "restart         " << restart_every << " restart.*.bin   # " << f.resume_script << " continues from the newest\n"
     << "run             " << d.steps << (resume ? " upto" : "") << "\n"
     << "print           \"jamscope-export: run complete at step $(step)\" file " << f.complete << "\n";
  return in.str();
  };
  d.input = deck_text(false);
  d.resume_input = deck_text(true);
  {
    std::ostringstream sh;
    sh << "#!/bin/sh\n"
       << "# Continues the LAMMPS run of " << f.input << " after it stopped (killed, out of time): finds the\n"
       << "# newest restart file, cuts every output back to its step and runs " << f.resume_input << " from there.\n"
       << "#   ./" << f.resume_script << "                   2 ranks with mpirun\n"
       << "#   NP=64 ./" << f.resume_script << "             64 ranks\n"
       << "#   LAUNCH=\"srun\" ./" << f.resume_script << "      the batch system's launcher\n"
       << "set -eu\ncd \"$(dirname \"$0\")\"\n"
       << "last=$(ls restart.*.bin 2>/dev/null | sed -n 's/^restart\\.\\([0-9]*\\)\\.bin$/\\1/p' | sort -n | tail -1)\n"
       << "[ -n \"$last\" ] || { echo \"" << f.resume_script << ": no restart.*.bin here: start with " << f.input
       << "\" >&2; exit 1; }\n"
       << "for f in " << f.particles << " " << f.pairs << " " << f.blade_contacts << (rough ? "" : " " + f.base_contacts)
       << "; do\n"
       << "  [ -f \"$f\" ] || continue\n"
       << "  awk -v last=\"$last\" '/^ITEM: TIMESTEP/ { getline step; keep = (step + 0 <= last);"
          " if (keep) { print \"ITEM: TIMESTEP\"; print step }; next } keep' \"$f\" > \"$f.cut\"\n"
       << "  mv \"$f.cut\" \"$f\"\n"
       << "done\n"
       << "awk -v last=\"$last\" 'NR == 1 || ($1 ~ /^[0-9]+$/ && $1 + 0 <= last)' " << f.signals << " > "
       << f.signals << ".cut\n"
       << "mv " << f.signals << ".cut " << f.signals << "\n"
       << "rm -f " << f.complete << "\n"
       << "echo \"" << f.resume_script << ": continuing from step $last (restart.$last.bin)\"\n"
       << "${LAUNCH:-mpirun -np ${NP:-2}} lmp -in " << f.resume_input << " -var restart_file \"restart.$last.bin\"\n";
    d.resume_script = sh.str();
  }

  // The mapping table.
  const double w = pp.work_of_adhesion;
  auto& m = d.mapping;
  m.push_back({"time step", g(dt) + " s (" + s4(scene.run.time_step_fraction) + " Rayleigh time)", "timestep " + g(dt), ""});
  m.push_back({"particles", std::to_string(d.particles) + " (ids 0..N-1)", "type 1, ids 1..N (jamscope id + 1), same positions and radii", ""});
  m.push_back({"particle E*", s4(pp.e_star) + " Pa", "jkr E = 2(1-nu^2)E* = " + s4(2.0 * (1.0 - nu * nu) * pp.e_star) + ", nu = " + s4(nu), ""});
  m.push_back({"surface energy", "Gamma = " + s4(c.surface_energy) + " J/m2 read as " +
                                     (c.contact.adhesion_convention == AdhesionConvention::edem ? "EDEM's (w = 2 Gamma)" : "the work of adhesion (w = Gamma)") +
                                     ": w = " + s4(w) + " J/m2",
               "jkr gamma = " + s4(gamma) + " (LAMMPS: F = 4E*a^3/3R - sqrt(16 pi gamma E* a^3), pull-off 3 pi gamma R)", ""});
  m.push_back({"JKR detachment", "at delta_c (dF/da = 0)", "at -a_c^2/(3R), a_c = (9 pi gamma R^2/(4E*))^(1/3): the same point", ""});
  m.push_back({"normal damping", "2 sqrt(5/6) beta sqrt(2E*a m*) v_n, e = " + s4(c.restitution),
               "damping tsuji alpha sqrt(4/3 E* a m*) v_n with e = " + s4(e_tsuji) + " (alpha = sqrt(5)|beta| = " + s4(alpha) + ")",
               ""});
  m.push_back({"tangential", "S_t = 8G*a, damping sqrt(S_t/S_n) x normal, mu = " + s4(pp.friction),
               "mindlin NULL (8G*a) x_gammat = " + s4(pp.tangential_damping_scale) + ", mu = " + s4(pp.friction),
               c.contact.friction_limit == FrictionLimit::offset
                   ? ""  // the friction cap mu|F_ne + 2 F_pulloff| in both
                   : "friction cap: LAMMPS mu|F_ne + 2 F_pulloff| (never zero under adhesion); jamscope mu max(F_net, 0) "
                     "(friction_limit = " + std::string(friction_limit_name(c.contact.friction_limit)) +
                         "; offset is LAMMPS's)"});
  if (pp.rolling_friction > 0.0)
    m.push_back({"rolling", "EPSD2: k_r = " + s4(pp.rolling_stiffness_factor) + " S_n mu_r^2 R*^2 per contact, eta = " + s4(pp.rolling_damping) + ", mu_r = " + s4(pp.rolling_friction),
                 "sds k_roll = " + s4(rr.k_roll) + " N/m, gamma_roll = " + s4(rr.gamma_roll) + " N s/m, mu_roll = " + s4(pp.rolling_friction),
                 "SDS has one k_roll: jamscope's at two median particles (r = " + s4(median) + " m) at the JKR zero-load radius a0 = " +
                     s4(rr.a0) + " m; " +
                     (c.contact.rolling_limit == RollingLimit::offset
                          ? std::string("the cap mu_r R*|F_n + 2F_pulloff| in both (rolling_limit = offset)")
                          : std::string("the cap mu_r R*|F_n + 2F_pulloff| against jamscope's mu_r R* |F_n| (rolling_limit = ") +
                                rolling_limit_name(c.contact.rolling_limit) + "; offset is LAMMPS's)") +
                     "; LAMMPS's damping acts also at the cap"});
  m.push_back({rough ? "rough base" : "smooth base",
               rough ? std::to_string(d.caps) + " caps of radius " + s4(c.cap_radius) + " m, pitch " + s4(c.cap_spacing) + " m, Ra " + s4(d.base_roughness_ra) + " m"
                     : "plane z = 0, sand",
               rough ? "type 2 atoms held by fix freeze (m* = particle mass), cap-cap pairs excluded"
                     : "fix wall/gran zplane 0: dmt E = 2(1-nu)E* = " + s4(2.0 * (1.0 - nu) * pp.e_star) + ", gamma' = 0.75 gamma, k_t = 8G* = " + s4(8.0 * pp.g_star),
               rough ? "caps with centres beyond the box's x range are left out (jamscope keeps one more column at the far end)"
                     : "DMT, not JKR, on the wall (LAMMPS 2021's wall jkr has a wrong detachment distance and goes NaN): the same pull-off force, a constant adhesion while in contact and none once apart"});
  m.push_back({"blade", "steel block, E* = " + s4(pb.e_star) + " Pa, mu = " + s4(pb.friction) + ", analytic path",
               "region block side out, move v_blade_dx NULL v_blade_dz; fix wall/gran/region dmt E = " + s4(2.0 * (1.0 - nu) * pb.e_star) +
                   ", gamma' = 0.75 gamma, k_t = 8G* = " + s4(8.0 * pb.g_star) + ", mu = " + s4(pb.friction),
               "DMT as on the base; the region's velocity is a finite difference of its displacement (one step late); the blade spans y"});
  m.push_back({"timeline", "lift " + s4(l.lift_start_time) + " s + " + s4(c.lift_time) + " s, accelerate " + s4(c.accel_time) + " s to " + s4(c.blade_speed) + " m/s, end " + s4(l.end_time) + " s",
               "the same displacement, equal-style variables of step x dt; run " + std::to_string(d.steps) + " steps", ""});
  m.push_back({"domain", "x 0.." + s4(box.upper.x()) + " m, periodic y " + s4(c.width) + " m, z " + s4(box.lower.z()) + ".." + s4(box.upper.z()) + " m; leavers removed",
               "boundary f p f, thermo_modify lost ignore", "LAMMPS removes a leaver at its next re-neighbouring"});
  m.push_back({"outputs", "frames " + s4(c.frame_interval) + " s, contacts near the blade " + s4(c.contact_interval) + " s, signals " + s4(c.signal_interval) + " s",
               "all particles, all contacts every " + std::to_string(d.contact_every) + " steps; signals every " + std::to_string(d.signal_every) + " steps",
               "pair/local returns zeros for JKR pairs overlapping less than |delta_pulloff| (a LAMMPS 2021 bug): the import drops and counts them"});

  std::ostringstream rd;
  rd << "jamscope export lammps: the spreading case as a LAMMPS deck\n"
     << "Written by: " << command << "\n\n"
     << "Run (N MPI ranks, from this folder; LAMMPS 29 Sep 2021 or later with GRANULAR):\n"
     << "  mpirun -np N lmp -in " << f.input << "\n"
     << "If it stops (killed, out of time), continue from its newest restart file:\n"
     << "  ./" << f.resume_script << "          (NP=N ./" << f.resume_script << ", or LAUNCH=\"srun\" ./" << f.resume_script << ")\n"
     << "Then import and analyse with jamscope:\n"
     << "  jamscope import . --out run.h5\n  jamscope analyse run.h5 --out run-analysis\n\n"
     << "Files: " << f.data << " (" << d.particles << " particles" << (rough ? ", " + std::to_string(d.caps) + " base caps" : "")
     << "), " << f.input << "; the run writes " << f.particles << ", " << f.pairs << ", " << f.blade_contacts
     << (rough ? "" : ", " + f.base_contacts) << ", " << f.signals << ", log.lammps and, last, " << f.complete << ".\n\n"
     << "Mapping (jamscope -> LAMMPS; 'differs' says what is not the same):\n";
  for (const auto& row : m) {
    rd << "\n- " << row.quantity << "\n    jamscope: " << row.jamscope << "\n    LAMMPS:   " << row.lammps << "\n";
    if (!row.differs.empty()) rd << "    differs:  " << row.differs << "\n";
  }
  d.readme = rd.str();
  return d;
}

}  // namespace jam
