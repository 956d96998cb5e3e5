// `jamscope export lammps` (sim/output/lammps_deck): the deck holds jamscope's heap and
// caps bit for bit, and its coefficients are the mapping of docs/lammps.md: JKR E from E*,
// gamma unchanged (LAMMPS's gamma is half the work of adhesion, jamscope's edem value), the
// Tsuji restitution whose alpha makes LAMMPS's damping force jamscope's, the walls' E from
// fix wall/gran's own E* = E/(2(1-nu)). LAMMPS itself runs the deck in tests/lammps.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "sim/contact/pair_table.hpp"
#include "sim/geometry/box.hpp"
#include "sim/output/lammps_data.hpp"
#include "sim/output/lammps_deck.hpp"
#include "sim/scene/spreading_case.hpp"
#include "sim/scene/walls.hpp"
#include "sim/schema/errors.hpp"

namespace test_lammps_deck {

// The words after `prefix` on the deck line that starts with it.
std::vector<std::string> words_after(const std::string& deck, const std::string& prefix) {
  std::istringstream in(deck);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::istringstream w(line.substr(prefix.size()));
    std::vector<std::string> out;
    for (std::string x; w >> x;) out.push_back(x);
    return out;
  }
  ADD_FAILURE() << "no line starting with '" << prefix << "'";
  return {};
}

jam::SpreadingCase smoke(jam::BaseType base) {
  jam::SpreadingCase c = jam::spreading_preset("smoke");
  c.base = base;
  return c;
}

TEST(LammpsDeck, DataFileHoldsTheHeapAndTheCapsBitForBit) {
  const jam::SpreadingCase c = smoke(jam::BaseType::rough);
  const jam::LammpsDeck d = jam::make_lammps_deck(c, "test");
  const jam::Scene s = jam::build_spreading_scene(c);
  const std::string path = ::testing::TempDir() + "jamscope_deck_" + std::to_string(::getpid()) + ".data";
  std::ofstream(path) << d.data;
  const jam::LammpsData data = jam::read_lammps_data(path);
  std::remove(path.c_str());
  ASSERT_EQ(static_cast<std::int64_t>(data.atoms.size()), d.particles + d.caps);
  ASSERT_EQ(d.particles, static_cast<std::int64_t>(s.particles.size()));
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const auto& a = data.atoms[i];
    EXPECT_EQ(a.id, s.particles[i].id + 1);
    EXPECT_EQ(a.type, 1);
    EXPECT_EQ(a.diameter, 2.0 * s.particles[i].radius);
    EXPECT_EQ(a.x, s.particles[i].position) << "particle " << i;
  }
  jam::Box box;
  box.lower = s.domain.lower;
  box.upper = s.domain.upper;
  const jam::RoughBase rb = jam::build_rough_base(s.walls[0], 0, box);
  std::size_t k = s.particles.size(), inside = 0;
  for (const auto& x : rb.centres) {
    if (!(x.x() < box.upper.x())) continue;  // read_data refuses atoms beyond the box
    ++inside;
    ASSERT_LT(k, data.atoms.size());
    EXPECT_EQ(data.atoms[k].type, 2);
    EXPECT_EQ(data.atoms[k].diameter, 2.0 * c.cap_radius);
    EXPECT_EQ(data.atoms[k].x, x);
    ++k;
  }
  EXPECT_EQ(static_cast<std::int64_t>(inside), d.caps);
  EXPECT_GT(d.caps, 300);
  EXPECT_EQ(data.upper.x(), s.domain.upper.x());
  EXPECT_EQ(data.lower.z(), s.domain.lower.z());
  EXPECT_NE(d.base_caps.find("ITEM: ATOMS id type x y z vx vy vz radius"), std::string::npos);
  EXPECT_NE(d.input.find("fix             base caps freeze"), std::string::npos);
  EXPECT_NE(d.input.find("exclude type 2 2"), std::string::npos);
}

TEST(LammpsDeck, TsujiRestitutionInvertsLammpsPolynomial) {
  // LAMMPS's alpha(e) at 0.7 and its ends.
  EXPECT_NEAR(jam::tsuji_alpha(0.7), 0.1784051, 1e-7);
  EXPECT_NEAR(jam::tsuji_alpha(0.0), 1.2728, 1e-12);
  EXPECT_NEAR(jam::tsuji_alpha(1.0), 0.0003, 1e-12);
  for (double a : {0.01, 0.1, 0.2522, 0.5, 1.0}) {
    const double e = jam::tsuji_restitution_for_alpha(a);
    EXPECT_NEAR(jam::tsuji_alpha(e), a, 1e-12) << a;
  }
  EXPECT_THROW(jam::tsuji_restitution_for_alpha(1.5), jam::ConfigError);
  EXPECT_THROW(jam::tsuji_restitution_for_alpha(0.0), jam::ConfigError);
}

TEST(LammpsDeck, PairCoefficientsAreJamscopesLawInLammpsTerms) {
  const jam::SpreadingCase c = smoke(jam::BaseType::rough);
  const jam::LammpsDeck d = jam::make_lammps_deck(c, "test");
  const jam::PairTable t = jam::build_pair_table(jam::build_spreading_scene(c));
  const jam::PairParams& p = t(0, 0);
  const auto w = words_after(d.input, "pair_coeff      1 1 ");
  ASSERT_GE(w.size(), 17u);
  EXPECT_EQ(w[0], "jkr");
  const double nu = std::stod(w[3]);
  EXPECT_NEAR(std::stod(w[1]) / (2.0 * (1.0 - nu * nu)), p.e_star, 1e-6 * p.e_star);  // LAMMPS's E*
  // LAMMPS's gamma is half the work of adhesion: Gamma / 2 under the default (w = Gamma)
  EXPECT_NEAR(std::stod(w[4]), 0.5 * p.work_of_adhesion, 1e-15);
  EXPECT_NEAR(p.work_of_adhesion, c.surface_energy, 1e-18);
  // Tsuji: alpha sqrt(4/3 E* a m*) = jamscope's 2 sqrt(5/6) |beta| sqrt(2 E* a m*).
  const double alpha = jam::tsuji_alpha(std::stod(w[2]));
  EXPECT_NEAR(alpha * std::sqrt(4.0 / 3.0), 2.0 * std::sqrt(5.0 / 6.0) * std::abs(p.beta) * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(w[5], "tangential");
  EXPECT_EQ(w[7], "NULL");
  EXPECT_NEAR(std::stod(w[8]), std::sqrt(4.0 * p.g_star / p.e_star), 1e-15);  // sqrt(S_t / S_n)
  EXPECT_EQ(std::stod(w[9]), c.friction);
  EXPECT_EQ(w[10], "rolling");
  EXPECT_EQ(std::stod(w[14]), c.rolling_friction);
  EXPECT_EQ(w.back(), "tsuji");
  // The blade: steel, its own friction, fix wall/gran's E* = E / (2 (1 - nu)).
  const auto b = words_after(d.input, "fix             blade grains wall/gran/region granular ");
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b[0], "dmt");
  EXPECT_NEAR(std::stod(b[1]) / (2.0 * (1.0 - std::stod(b[3]))), t(0, 1).e_star, 1e-6 * t(0, 1).e_star);
  // DMT pull-off 4 pi g' R = JKR's 3 pi g R, with LAMMPS's g half the work of adhesion
  EXPECT_NEAR(std::stod(b[4]), 0.75 * 0.5 * t(0, 1).work_of_adhesion, 1e-18);
  EXPECT_NEAR(std::stod(b[7]), 8.0 * t(0, 1).g_star, 1e-6 * t(0, 1).g_star);
  EXPECT_EQ(std::stod(b[9]), c.blade_friction);
}

// LAMMPS's caps are jamscope's "offset" caps: with them the mapping table says exact; with
// "net" it lists the difference.
TEST(LammpsDeck, TheOffsetCapsAreLammpsOwn) {
  jam::SpreadingCase c = smoke(jam::BaseType::rough);
  c.contact.friction_limit = jam::FrictionLimit::net;
  c.contact.rolling_limit = jam::RollingLimit::net;
  auto row = [](const jam::LammpsDeck& d, const std::string& quantity) {
    for (const auto& r : d.mapping)
      if (r.quantity == quantity) return r.differs;
    ADD_FAILURE() << "no row " << quantity;
    return std::string();
  };
  const jam::LammpsDeck net = jam::make_lammps_deck(c, "test");
  EXPECT_NE(row(net, "tangential").find("jamscope mu max(F_net, 0)"), std::string::npos);
  EXPECT_NE(row(net, "rolling").find("against jamscope's"), std::string::npos);
  c.contact.friction_limit = jam::FrictionLimit::offset;
  c.contact.rolling_limit = jam::RollingLimit::offset;
  const jam::LammpsDeck offset = jam::make_lammps_deck(c, "test");
  EXPECT_EQ(row(offset, "tangential"), "");  // exact
  EXPECT_NE(row(offset, "rolling").find("in both (rolling_limit = offset)"), std::string::npos);
  EXPECT_EQ(offset.input, net.input);  // LAMMPS runs the same deck either way
}

TEST(LammpsDeck, SmoothBaseIsAWallAndTheTimelineIsJamscopes) {
  const jam::SpreadingCase c = smoke(jam::BaseType::smooth);
  const jam::LammpsDeck d = jam::make_lammps_deck(c, "test");
  EXPECT_EQ(d.caps, 0);
  EXPECT_TRUE(d.base_caps.empty());
  EXPECT_NE(d.input.find("wall/gran granular dmt"), std::string::npos);
  EXPECT_NE(d.input.find("zplane 0.0 NULL contacts"), std::string::npos);
  EXPECT_NE(d.input.find("dump            base_contacts"), std::string::npos);
  EXPECT_EQ(d.input.find("freeze"), std::string::npos);
  const jam::SpreadingLayout l = jam::spreading_layout(c);
  EXPECT_EQ(d.steps, std::llround(l.end_time / d.time_step));
  EXPECT_EQ(words_after(d.input, "run             ").at(0), std::to_string(d.steps));
  EXPECT_EQ(d.contact_every, std::llround(c.contact_interval / d.time_step));
  EXPECT_NE(d.readme.find("mpirun -np N lmp -in in.jamscope"), std::string::npos);
  EXPECT_NE(d.readme.find("differs:"), std::string::npos);
}

TEST(LammpsDeck, ABadCaseIsRefusedBeforeAnyDeck) {
  jam::SpreadingCase c = smoke(jam::BaseType::rough);
  c.gap_height = -1e-4;
  EXPECT_THROW(jam::make_lammps_deck(c, "test"), jam::ConfigError);
}

}  // namespace test_lammps_deck
