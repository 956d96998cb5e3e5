// Scene files: every key lands in the right Scene field with its exact value,
// the documented examples load, and every kind of bad input is rejected with a
// message that names the file, the dotted key and what was expected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "sim/schema/errors.hpp"
#include "sim/scene/scene_toml.hpp"
#include "sim/scene/scene_validate.hpp"

namespace test_scene_config {

using jam::Vec3;

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

std::string source_dir() {
  const char* dir = std::getenv("JAMSCOPE_SOURCE_DIR");
  return dir ? dir : "";
}

// A scene file assembled from sections, so each bad-input case changes one
// part of an otherwise valid scene.
struct SceneText {
  std::string top;  // top-level keys, before the first table header
  std::string run = "duration = 1e-3\n";
  std::string domain = "lower = [0, 0, 0]\nupper = [1e-3, 1e-3, 1e-3]\n";
  std::string contact;
  std::string materials =
      "[[materials]]\nname = \"sand\"\ndensity = 2650\nyoungs_modulus = 50e6\npoisson_ratio = 0.3\n";
  std::string interaction;
  std::string tail;  // [[interactions]], [[walls]], [[particles]], extra top-level tables

  std::string str() const {
    return top + "[run]\n" + run + "[domain]\n" + domain + "[contact]\n" + contact + materials + "[interaction]\n" +
           interaction + tail;
  }
};

const std::string kParticle = "[[particles]]\nposition = [5e-4, 5e-4, 5e-4]\nradius = 1e-4\nmaterial = \"sand\"\n";

std::string particle_at(const std::string& position, const std::string& radius = "1e-4") {
  return "[[particles]]\nposition = " + position + "\nradius = " + radius + "\nmaterial = \"sand\"\n";
}

// ---------------------------------------------------------------------------
// Round trip: every key of the format, with values chosen so that a key read
// into the wrong field would show.

const char* const kFullScene = R"(
[run]
time_step = 2.5e-7
time_step_fraction = 0.25
force_time_step = true
duration = 0.003
output_interval = 1e-4
gravity = [0.5, 0, -9.81]
threads = 2
skin = 2e-5
seed = 42

[domain]
lower = [-1e-3, 0, -2e-4]
upper = [4e-3, 3e-3, 2e-3]

[contact]
adhesion_convention = "edem"
rolling_stiffness_factor = 2.25

[[materials]]
name = "sand"
density = 2650
youngs_modulus = 5e7
poisson_ratio = 0.3

[[materials]]
name = "steel"
density = 7980.5
youngs_modulus = 193e9
poisson_ratio = 0.29

[interaction]
friction = 0.65
restitution = 0.7
rolling_friction = 0.8
rolling_damping = 0.25
surface_energy = 8e-3

[[interactions]]
materials = ["sand", "steel"]
friction = 0.44
surface_energy = 4e-3

[[interactions]]
materials = ["steel", "steel"]
friction = 0.2
restitution = 0.9
rolling_friction = 0.1
rolling_damping = 0.5
surface_energy = 0

[[walls]]
type = "plane"
name = "base"
material = "sand"
point = [0, 0, 1e-5]
normal = [0, 0, 2]

[[walls]]
type = "block"
name = "blade"
material = "steel"
lower = [-5e-4, 0, 1e-4]
upper = [0, 3e-3, 1.5e-3]
[[walls.motion]]
t_begin = 0
t_end = 0.005
velocity = [0, 0, 0.06]
[[walls.motion]]
t_begin = 0.005
t_end = 0.025
velocity = [0, 0, 0]
velocity_end = [0.08, 0, 0]
[[walls.motion]]
t_begin = 0.025
velocity = [0.08, 0, 0]

[[walls]]
type = "rough_plane"
name = "rough"
material = "sand"
top_z = -1e-5
cap_radius = 5e-5
cap_spacing = 6e-5
cap_jitter = 1e-5
cap_seed = 7

[[particles]]
id = 10
position = [1e-3, 1.5e-3, 2e-4]
velocity = [0.1, -0.2, 0.3]
angular_velocity = [1, 2, 3]
radius = 1e-4
material = "sand"

[[particles]]
position = [2e-3, 5e-4, 3e-4]
radius = 8e-5
material = "steel"
)";

TEST(SceneConfig, RoundTripRunDomainContact) {
  const jam::Scene s = jam::load_scene_string(kFullScene, "full.toml");
  EXPECT_EQ(s.source_file, "full.toml");
  EXPECT_EQ(s.source_text, kFullScene);

  EXPECT_EQ(s.run.time_step, 2.5e-7);
  EXPECT_EQ(s.run.time_step_fraction, 0.25);
  EXPECT_TRUE(s.run.force_time_step);
  EXPECT_EQ(s.run.duration, 0.003);
  EXPECT_EQ(s.run.output_interval, 1e-4);
  EXPECT_EQ(s.run.gravity, Vec3(0.5, 0, -9.81));
  EXPECT_EQ(s.run.threads, 2);
  EXPECT_EQ(s.run.skin, 2e-5);
  EXPECT_EQ(s.run.seed, 42u);

  EXPECT_EQ(s.domain.lower, Vec3(-1e-3, 0, -2e-4));
  EXPECT_EQ(s.domain.upper, Vec3(4e-3, 3e-3, 2e-3));

  EXPECT_EQ(s.contact.adhesion_convention, jam::AdhesionConvention::edem);  // not the default
  EXPECT_EQ(s.contact.rolling_stiffness_factor, 2.25);
}

TEST(SceneConfig, RoundTripMaterialsAndInteractions) {
  const jam::Scene s = jam::load_scene_string(kFullScene, "full.toml");
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "sand");
  EXPECT_EQ(s.materials[0].density, 2650.0);  // an integer where a float is expected
  EXPECT_EQ(s.materials[0].youngs_modulus, 5e7);
  EXPECT_EQ(s.materials[0].poisson_ratio, 0.3);
  EXPECT_EQ(s.materials[1].name, "steel");
  EXPECT_EQ(s.materials[1].density, 7980.5);
  EXPECT_EQ(s.materials[1].youngs_modulus, 193e9);
  EXPECT_EQ(s.materials[1].poisson_ratio, 0.29);

  const jam::InteractionSpec& d = s.default_interaction;
  EXPECT_EQ(d.material_a, "");
  EXPECT_EQ(d.material_b, "");
  EXPECT_EQ(d.friction, 0.65);
  EXPECT_EQ(d.restitution, 0.7);
  EXPECT_EQ(d.rolling_friction, 0.8);
  EXPECT_EQ(d.rolling_damping, 0.25);
  EXPECT_EQ(d.surface_energy, 8e-3);

  ASSERT_EQ(s.interactions.size(), 2u);
  const jam::InteractionSpec& a = s.interactions[0];  // inherits what it does not set
  EXPECT_EQ(a.material_a, "sand");
  EXPECT_EQ(a.material_b, "steel");
  EXPECT_EQ(a.friction, 0.44);
  EXPECT_EQ(a.restitution, 0.7);
  EXPECT_EQ(a.rolling_friction, 0.8);
  EXPECT_EQ(a.rolling_damping, 0.25);
  EXPECT_EQ(a.surface_energy, 4e-3);
  const jam::InteractionSpec& b = s.interactions[1];
  EXPECT_EQ(b.material_a, "steel");
  EXPECT_EQ(b.material_b, "steel");
  EXPECT_EQ(b.friction, 0.2);
  EXPECT_EQ(b.restitution, 0.9);
  EXPECT_EQ(b.rolling_friction, 0.1);
  EXPECT_EQ(b.rolling_damping, 0.5);
  EXPECT_EQ(b.surface_energy, 0.0);
}

TEST(SceneConfig, RoundTripWalls) {
  const jam::Scene s = jam::load_scene_string(kFullScene, "full.toml");
  ASSERT_EQ(s.walls.size(), 3u);

  const jam::WallSpec& plane = s.walls[0];
  EXPECT_EQ(plane.kind, jam::WallKind::plane);
  EXPECT_EQ(plane.name, "base");
  EXPECT_EQ(plane.material, "sand");
  EXPECT_EQ(plane.point, Vec3(0, 0, 1e-5));
  EXPECT_EQ(plane.normal, Vec3(0, 0, 1));  // normalised on loading

  const jam::WallSpec& block = s.walls[1];
  EXPECT_EQ(block.kind, jam::WallKind::block);
  EXPECT_EQ(block.name, "blade");
  EXPECT_EQ(block.material, "steel");
  EXPECT_EQ(block.lower, Vec3(-5e-4, 0, 1e-4));
  EXPECT_EQ(block.upper, Vec3(0, 3e-3, 1.5e-3));
  const auto& seg = block.motion.segments;
  ASSERT_EQ(seg.size(), 3u);
  EXPECT_EQ(seg[0].t_begin, 0.0);
  EXPECT_EQ(seg[0].t_end, 0.005);
  EXPECT_EQ(seg[0].v_begin, Vec3(0, 0, 0.06));
  EXPECT_EQ(seg[0].v_end, Vec3(0, 0, 0.06));  // velocity_end absent: constant
  EXPECT_EQ(seg[1].t_begin, 0.005);
  EXPECT_EQ(seg[1].t_end, 0.025);
  EXPECT_EQ(seg[1].v_begin, Vec3(0, 0, 0));
  EXPECT_EQ(seg[1].v_end, Vec3(0.08, 0, 0));
  EXPECT_EQ(seg[2].t_begin, 0.025);
  EXPECT_EQ(seg[2].t_end, std::numeric_limits<double>::infinity());  // t_end absent: forever
  EXPECT_EQ(seg[2].v_begin, Vec3(0.08, 0, 0));
  EXPECT_EQ(seg[2].v_end, Vec3(0.08, 0, 0));

  const jam::WallSpec& rough = s.walls[2];
  EXPECT_EQ(rough.kind, jam::WallKind::rough_plane);
  EXPECT_EQ(rough.name, "rough");
  EXPECT_EQ(rough.material, "sand");
  EXPECT_EQ(rough.top_z, -1e-5);
  EXPECT_EQ(rough.cap_radius, 5e-5);
  EXPECT_EQ(rough.cap_spacing, 6e-5);
  EXPECT_EQ(rough.cap_jitter, 1e-5);
  EXPECT_EQ(rough.cap_seed, 7u);
}

TEST(SceneConfig, RoundTripParticles) {
  const jam::Scene s = jam::load_scene_string(kFullScene, "full.toml");
  ASSERT_EQ(s.particles.size(), 2u);
  const jam::ParticleSpec& p = s.particles[0];
  EXPECT_EQ(p.id, 10);
  EXPECT_EQ(p.position, Vec3(1e-3, 1.5e-3, 2e-4));
  EXPECT_EQ(p.velocity, Vec3(0.1, -0.2, 0.3));
  EXPECT_EQ(p.angular_velocity, Vec3(1, 2, 3));
  EXPECT_EQ(p.radius, 1e-4);
  EXPECT_EQ(p.material, "sand");
  const jam::ParticleSpec& q = s.particles[1];
  EXPECT_EQ(q.id, -1);
  EXPECT_EQ(q.position, Vec3(2e-3, 5e-4, 3e-4));
  EXPECT_EQ(q.velocity, Vec3::Zero());
  EXPECT_EQ(q.angular_velocity, Vec3::Zero());
  EXPECT_EQ(q.radius, 8e-5);
  EXPECT_EQ(q.material, "steel");
}

TEST(SceneConfig, DefaultsOfAMinimalScene) {
  const jam::Scene s = jam::load_scene_string(SceneText{}.str());
  const jam::RunSpec run;
  EXPECT_EQ(s.source_file, "<string>");
  EXPECT_EQ(s.run.time_step, run.time_step);
  EXPECT_EQ(s.run.time_step_fraction, run.time_step_fraction);
  EXPECT_EQ(s.run.force_time_step, run.force_time_step);
  EXPECT_EQ(s.run.output_interval, run.output_interval);
  EXPECT_EQ(s.run.gravity, run.gravity);
  EXPECT_EQ(s.run.threads, run.threads);
  EXPECT_EQ(s.run.skin, run.skin);
  EXPECT_EQ(s.run.seed, run.seed);
  // The calibrated model (docs/calibration.md): w = Gamma, the offset rolling cap.
  EXPECT_EQ(s.contact.adhesion_convention, jam::AdhesionConvention::work_of_adhesion);
  EXPECT_EQ(s.contact.rolling_limit, jam::RollingLimit::offset);
  EXPECT_EQ(s.contact.friction_limit, jam::FrictionLimit::net);
  EXPECT_EQ(s.contact.rolling_stiffness_factor, 3.0);
  const jam::InteractionSpec def;
  EXPECT_EQ(s.default_interaction.friction, def.friction);
  EXPECT_EQ(s.default_interaction.restitution, def.restitution);
  EXPECT_EQ(s.default_interaction.rolling_friction, def.rolling_friction);
  EXPECT_EQ(s.default_interaction.rolling_damping, def.rolling_damping);
  EXPECT_EQ(s.default_interaction.surface_energy, def.surface_energy);
  EXPECT_TRUE(s.interactions.empty());
  EXPECT_TRUE(s.walls.empty());
  EXPECT_TRUE(s.particles.empty());
}

TEST(SceneConfig, OutputCaptureIsReadAndCheckedWithItsKey) {
  SceneText t;
  EXPECT_FALSE(jam::load_scene_string(t.str()).capture.enabled());  // off without [output.capture]
  t.tail = "[output.capture]\ninterval = 2e-5\nsigmas = 4\noff_sigmas = 1.5\npre = 3e-4\npost = 2e-4\nbaseline_span = 0.05\n";
  const jam::Scene s = jam::load_scene_string(t.str());
  EXPECT_EQ(s.capture.interval, 2e-5);
  EXPECT_EQ(s.capture.sigmas, 4.0);
  EXPECT_EQ(s.capture.off_sigmas, 1.5);
  EXPECT_EQ(s.capture.pre, 3e-4);
  EXPECT_EQ(s.capture.post, 2e-4);
  EXPECT_EQ(s.capture.baseline_span, 0.05);
  t.tail = "[output.capture]\ninterval = 2e-5\noff_sigmas = 9\n";
  try {
    jam::load_scene_string(t.str());
    FAIL() << "no error";
  } catch (const jam::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("output.capture.off_sigmas: expected a number in [0, capture_sigmas], got 9"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("got 9"), std::string(e.what()).rfind("got 9")) << e.what();  // said once
  }
  t.tail = "[output.capture]\nintervall = 2e-5\n";
  EXPECT_THROW(jam::load_scene_string(t.str()), jam::ConfigError);
}

TEST(SceneConfig, PlaneDefaultsAndInlineParticleTables) {
  SceneText t;
  // Top-level keys must come before the first table header.
  t.top =
      "particles = [ { position = [1e-4, 2e-4, 3e-4], radius = 5e-5, material = \"sand\" },\n"
      "              { position = [4e-4, 2e-4, 3e-4], radius = 5e-5, material = \"sand\" } ]\n";
  t.tail = "[[walls]]\ntype = \"plane\"\nmaterial = \"sand\"\npoint = [0, 0, 0]\n";
  const std::string text = t.str();
  const jam::Scene s = jam::load_scene_string(text);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_EQ(s.particles[1].position, Vec3(4e-4, 2e-4, 3e-4));
  ASSERT_EQ(s.walls.size(), 1u);
  EXPECT_EQ(s.walls[0].name, "");
  EXPECT_EQ(s.walls[0].normal, Vec3(0, 0, 1));
}

// ---------------------------------------------------------------------------
// Example scenes of docs/scene-format.md.

class ExampleScene : public ::testing::TestWithParam<const char*> {};

TEST_P(ExampleScene, Loads) {
  ASSERT_FALSE(source_dir().empty()) << "JAMSCOPE_SOURCE_DIR is not set (ctest sets it)";
  const std::string path = source_dir() + "/docs/examples/" + GetParam() + ".toml";
  const jam::Scene s = jam::load_scene_file(path);
  EXPECT_EQ(s.source_file, path);
  EXPECT_FALSE(s.source_text.empty());
  EXPECT_FALSE(s.particles.empty());
  ASSERT_FALSE(s.materials.empty());
  EXPECT_EQ(s.materials[0].density, 2650.0);  // the paper's sand
  EXPECT_EQ(s.materials[0].youngs_modulus, 50e6);
  EXPECT_EQ(s.default_interaction.surface_energy, 8e-3);
  EXPECT_GT(s.run.duration, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Docs, ExampleScene,
                         ::testing::Values("two_particle_collision", "sphere_resting_on_base",
                                           "sphere_rolling_on_plane"));

TEST(SceneConfig, ExampleSpecifics) {
  ASSERT_FALSE(source_dir().empty());
  const std::string dir = source_dir() + "/docs/examples/";
  const jam::Scene collision = jam::load_scene_file(dir + "two_particle_collision.toml");
  ASSERT_EQ(collision.particles.size(), 2u);
  EXPECT_EQ(collision.run.gravity, Vec3::Zero());
  EXPECT_LT((collision.particles[0].velocity + collision.particles[1].velocity).norm(), 1e-12);

  const jam::Scene resting = jam::load_scene_file(dir + "sphere_resting_on_base.toml");
  ASSERT_EQ(resting.walls.size(), 1u);
  EXPECT_EQ(resting.walls[0].name, "base");
  ASSERT_EQ(resting.particles.size(), 1u);
  EXPECT_EQ(resting.particles[0].position.z(), resting.particles[0].radius);  // just touching

  const jam::Scene rolling = jam::load_scene_file(dir + "sphere_rolling_on_plane.toml");
  ASSERT_EQ(rolling.particles.size(), 1u);
  const jam::ParticleSpec& p = rolling.particles[0];
  EXPECT_DOUBLE_EQ(p.velocity.x(), p.radius * p.angular_velocity.y());  // rolls without slip
}

// ---------------------------------------------------------------------------
// Files.

std::string temp_file(const std::string& stem, const std::string& text) {
  const std::string path = ::testing::TempDir() + "jamscope_" + stem + "_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(path) << text;
  return path;
}

TEST(SceneConfig, SectionOfTheWrongType) {
  try {
    jam::load_scene_string("run = 3\n", "bad.toml");
    FAIL() << "accepted";
  } catch (const jam::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "bad.toml: run: expected a table, got integer");
  }
}

TEST(SceneConfig, FileStoresPathAndText) {
  const std::string text = SceneText{}.str();
  const std::string path = temp_file("good", text);
  const jam::Scene s = jam::load_scene_file(path);
  EXPECT_EQ(s.source_file, path);
  EXPECT_EQ(s.source_text, text);
  std::remove(path.c_str());
}

TEST(SceneConfig, MissingFileIsAnIoErrorNamingThePath) {
  const std::string path = "/nonexistent/dir/scene.toml";
  try {
    jam::load_scene_file(path);
    FAIL() << "no error";
  } catch (const jam::IoError& e) {
    EXPECT_TRUE(contains(e.what(), path));
  }
  EXPECT_THROW(jam::load_scene_file(::testing::TempDir()), jam::IoError);  // a directory
}

TEST(SceneConfig, SyntaxErrorNamesFileLineAndColumn) {
  const std::string path = temp_file("syntax", "[run]\nduration = 1e-3\n[domain\n");
  try {
    jam::load_scene_file(path);
    FAIL() << "no error";
  } catch (const jam::ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_TRUE(contains(e.what(), path + ": line 3, column "));
  }
  std::remove(path.c_str());
}

TEST(SceneConfig, FileValuesAreValidatedWithTheFileName) {
  SceneText t;
  t.run = "duration = -1\n";
  const std::string path = temp_file("negative", t.str());
  try {
    jam::load_scene_file(path);
    FAIL() << "no error";
  } catch (const jam::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": run.duration: expected > 0, got -1");
  }
  std::remove(path.c_str());
}

// ---------------------------------------------------------------------------
// Bad input: each case changes one thing in a valid scene and names the key
// and the expected-value wording the message must contain.

struct BadCase {
  const char* name;
  std::function<void(SceneText&)> edit;
  std::string key;       // the dotted key, exactly
  std::string expected;  // a part of the problem text
};

std::ostream& operator<<(std::ostream& out, const BadCase& c) { return out << c.name; }

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, IsRejectedWithFileKeyAndExpectation) {
  const BadCase& c = GetParam();
  SceneText t;
  c.edit(t);
  try {
    jam::load_scene_string(t.str(), "bad.toml");
    FAIL() << "accepted:\n" << t.str();
  } catch (const jam::ConfigError& e) {
    EXPECT_EQ(e.file(), "bad.toml");
    EXPECT_EQ(e.key(), c.key);
    EXPECT_TRUE(contains(e.what(), "bad.toml: " + c.key + ": "));
    EXPECT_TRUE(contains(e.what(), c.expected));
  }
}

const std::string kBlade =
    "[[walls]]\ntype = \"block\"\nmaterial = \"sand\"\nlower = [0, 0, 0]\nupper = [1e-4, 1e-3, 1e-3]\n";

std::string segment(const std::string& body) { return "[[walls.motion]]\n" + body; }

const BadCase kFormatCases[] = {
    {"SyntaxError", [](SceneText& t) { t.top = "x = [1, 2\n"; }, "line 2, column 1", "array"},
    {"UnknownTopLevelKey", [](SceneText& t) { t.tail = "[outputs]\n"; }, "outputs",
     "unknown key; expected one of run, output, domain, contact, materials, interaction, interactions, walls, particles"},
    {"UnknownRunKey", [](SceneText& t) { t.run += "durration = 1\n"; }, "run.durration",
     "unknown key; expected one of time_step, time_step_fraction, force_time_step, duration"},
    {"UnknownPlaneKey",
     [](SceneText& t) {
       t.tail = "[[walls]]\ntype = \"plane\"\nmaterial = \"sand\"\npoint = [0, 0, 0]\nnromal = [0, 0, 1]\n";
     },
     "walls[0].nromal", "unknown key; expected one of type, name, material, point, normal"},
    {"BlockKeyOnAPlane",
     [](SceneText& t) {
       t.tail = "[[walls]]\ntype = \"plane\"\nmaterial = \"sand\"\npoint = [0, 0, 0]\nlower = [0, 0, 0]\n";
     },
     "walls[0].lower", "unknown key; expected one of type, name, material, point, normal"},
    {"UnknownMotionKey",
     [](SceneText& t) { t.tail = kBlade + segment("t_begin = 0\nvelocity = [0, 0, 1]\nspeed = 1\n"); },
     "walls[0].motion[0].speed", "unknown key; expected one of t_begin, t_end, velocity, velocity_end"},
    {"UnknownParticleKey", [](SceneText& t) { t.tail = kParticle + "mass = 1\n"; }, "particles[0].mass",
     "unknown key; expected one of id, position, velocity, angular_velocity, radius, material"},
    {"UnknownMaterialKey", [](SceneText& t) { t.materials += "shear_modulus = 1\n"; }, "materials[0].shear_modulus",
     "unknown key; expected one of name, density, youngs_modulus, poisson_ratio"},
    {"UnknownInteractionKey", [](SceneText& t) { t.interaction = "frcition = 0.5\n"; }, "interaction.frcition",
     "unknown key; expected one of friction, restitution, rolling_friction, rolling_damping, surface_energy"},
    {"UnknownContactKey", [](SceneText& t) { t.contact = "convention = \"edem\"\n"; }, "contact.convention",
     "unknown key; expected one of adhesion_convention, rolling_stiffness_factor"},
    {"StringForNumber", [](SceneText& t) { t.run = "duration = \"1e-3\"\n"; }, "run.duration",
     "expected a number, got string"},
    {"BooleanForNumber", [](SceneText& t) { t.materials += "[[materials]]\nname = \"x\"\ndensity = true\n"; },
     "materials[1].density", "expected a number, got boolean"},
    {"NotFinite", [](SceneText& t) { t.run = "duration = inf\n"; }, "run.duration",
     "expected a finite number, got inf"},
    {"NaN", [](SceneText& t) { t.run = "duration = nan\n"; }, "run.duration", "expected a finite number"},
    {"VectorTooShort", [](SceneText& t) { t.domain = "lower = [0, 0]\nupper = [1, 1, 1]\n"; }, "domain.lower",
     "expected an array of 3 numbers, got an array of 2"},
    {"VectorTooLong", [](SceneText& t) { t.run += "gravity = [0, 0, -9.81, 0]\n"; }, "run.gravity",
     "expected an array of 3 numbers, got an array of 4"},
    {"VectorNotAnArray", [](SceneText& t) { t.run += "gravity = -9.81\n"; }, "run.gravity",
     "expected an array of 3 numbers, got float"},
    {"VectorElementType", [](SceneText& t) { t.run += "gravity = [0, 0, \"down\"]\n"; }, "run.gravity[2]",
     "expected a number, got string"},
    {"FloatForInteger", [](SceneText& t) { t.run += "threads = 1.5\n"; }, "run.threads",
     "expected an integer, got float"},
    {"IntegerForBoolean", [](SceneText& t) { t.run += "force_time_step = 1\n"; }, "run.force_time_step",
     "expected a boolean, got integer"},
    {"NegativeSeed", [](SceneText& t) { t.run += "seed = -1\n"; }, "run.seed", "expected an integer >= 0, got -1"},
    {"NumberForString", [](SceneText& t) { t.materials = "[[materials]]\nname = 3\n"; }, "materials[0].name",
     "expected a string, got integer"},
    {"WallsNotAnArray", [](SceneText& t) { t.top = "walls = 5\n"; }, "walls",
     "expected an array of tables, got integer"},
    {"MaterialsAsTable", [](SceneText& t) { t.materials = "[materials]\nname = \"sand\"\n"; }, "materials",
     "expected an array of tables, got table"},
    {"ParticleNotATable", [](SceneText& t) { t.top = "particles = [1, 2]\n"; }, "particles[0]",
     "expected a table, got integer"},
    {"BadAdhesionConvention", [](SceneText& t) { t.contact = "adhesion_convention = \"jkr\"\n"; },
     "contact.adhesion_convention", "expected \"edem\" or \"work_of_adhesion\", got \"jkr\""},
    {"BadWallType", [](SceneText& t) { t.tail = "[[walls]]\ntype = \"sphere\"\nmaterial = \"sand\"\n"; },
     "walls[0].type", "expected one of plane, block, rough_plane, cone, got \"sphere\""},
    {"InteractionMaterialsNotAPair",
     [](SceneText& t) { t.tail = "[[interactions]]\nmaterials = [\"sand\"]\nfriction = 0.3\n"; },
     "interactions[0].materials", "expected an array of 2 material names, got an array of 1"},
    {"InteractionMaterialsNotStrings", [](SceneText& t) { t.tail = "[[interactions]]\nmaterials = [\"sand\", 2]\n"; },
     "interactions[0].materials[1]", "expected a string, got integer"},
};

const BadCase kMissingCases[] = {
    {"MissingDuration", [](SceneText& t) { t.run = "time_step = 1e-7\n"; }, "run.duration",
     "missing required key; expected a number"},
    {"MissingDomainLower", [](SceneText& t) { t.domain = "upper = [1, 1, 1]\n"; }, "domain.lower",
     "missing required key; expected an array of 3 numbers"},
    {"MissingDensity", [](SceneText& t) { t.materials = "[[materials]]\nname = \"sand\"\nyoungs_modulus = 1\n"; },
     "materials[0].density", "missing required key; expected a number"},
    {"MissingMaterialName", [](SceneText& t) { t.materials = "[[materials]]\ndensity = 1\n"; }, "materials[0].name",
     "missing required key; expected a string"},
    {"MissingPoisson",
     [](SceneText& t) { t.materials = "[[materials]]\nname = \"s\"\ndensity = 1\nyoungs_modulus = 1\n"; },
     "materials[0].poisson_ratio", "missing required key"},
    {"MissingRadius", [](SceneText& t) { t.tail = "[[particles]]\nposition = [0, 0, 0]\nmaterial = \"sand\"\n"; },
     "particles[0].radius", "missing required key; expected a number"},
    {"MissingPosition", [](SceneText& t) { t.tail = "[[particles]]\nradius = 1e-4\nmaterial = \"sand\"\n"; },
     "particles[0].position", "missing required key; expected an array of 3 numbers"},
    {"MissingParticleMaterial", [](SceneText& t) { t.tail = "[[particles]]\nposition = [0, 0, 0]\nradius = 1e-4\n"; },
     "particles[0].material", "missing required key; expected a string"},
    {"MissingWallType", [](SceneText& t) { t.tail = "[[walls]]\nmaterial = \"sand\"\n"; }, "walls[0].type",
     "missing required key; expected one of plane, block, rough_plane"},
    {"MissingWallMaterial", [](SceneText& t) { t.tail = "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\n"; },
     "walls[0].material", "missing required key; expected a string"},
    {"MissingPlanePoint", [](SceneText& t) { t.tail = "[[walls]]\ntype = \"plane\"\nmaterial = \"sand\"\n"; },
     "walls[0].point", "missing required key"},
    {"MissingBlockUpper",
     [](SceneText& t) { t.tail = "[[walls]]\ntype = \"block\"\nmaterial = \"sand\"\nlower = [0, 0, 0]\n"; },
     "walls[0].upper", "missing required key"},
    {"MissingCapRadius",
     [](SceneText& t) { t.tail = "[[walls]]\ntype = \"rough_plane\"\nmaterial = \"sand\"\ncap_spacing = 1e-5\n"; },
     "walls[0].cap_radius", "missing required key"},
    {"MissingSegmentBegin", [](SceneText& t) { t.tail = kBlade + segment("velocity = [0, 0, 1]\n"); },
     "walls[0].motion[0].t_begin", "missing required key; expected a number"},
    {"MissingSegmentVelocity", [](SceneText& t) { t.tail = kBlade + segment("t_begin = 0\n"); },
     "walls[0].motion[0].velocity", "missing required key"},
    {"MissingPairMaterials", [](SceneText& t) { t.tail = "[[interactions]]\nfriction = 0.3\n"; },
     "interactions[0].materials", "missing required key; expected an array of 2 material names"},
};

std::string material(const std::string& density, const std::string& e, const std::string& nu,
                     const std::string& name = "sand") {
  return "[[materials]]\nname = \"" + name + "\"\ndensity = " + density + "\nyoungs_modulus = " + e +
         "\npoisson_ratio = " + nu + "\n";
}

std::string rough(const std::string& cap_radius, const std::string& cap_spacing, const std::string& jitter = "0") {
  return "[[walls]]\ntype = \"rough_plane\"\nmaterial = \"sand\"\ncap_radius = " + cap_radius +
         "\ncap_spacing = " + cap_spacing + "\ncap_jitter = " + jitter + "\n";
}

const BadCase kRangeCases[] = {
    {"DurationZero", [](SceneText& t) { t.run = "duration = 0\n"; }, "run.duration", "expected > 0, got 0"},
    {"NegativeTimeStep", [](SceneText& t) { t.run += "time_step = -1e-7\n"; }, "run.time_step", "expected >= 0"},
    {"TimeStepFractionZero", [](SceneText& t) { t.run += "time_step_fraction = 0\n"; }, "run.time_step_fraction",
     "expected > 0"},
    {"NegativeOutputInterval", [](SceneText& t) { t.run += "output_interval = -1e-4\n"; }, "run.output_interval",
     "expected >= 0, got -0.0001"},
    {"NegativeThreads", [](SceneText& t) { t.run += "threads = -2\n"; }, "run.threads", "expected >= 0"},
    {"HugeThreads", [](SceneText& t) { t.run += "threads = 10000000000\n"; }, "run.threads",
     "expected an integer that fits in 32 bits"},
    {"NegativeSkin", [](SceneText& t) { t.run += "skin = -1e-6\n"; }, "run.skin", "expected >= 0"},
    {"DomainInverted", [](SceneText& t) { t.domain = "lower = [0, 0, 0]\nupper = [1e-3, 0, 1e-3]\n"; }, "domain.upper",
     "expected every component > domain.lower [0, 0, 0], got [0.001, 0, 0.001]"},
    {"RollingStiffnessZero", [](SceneText& t) { t.contact = "rolling_stiffness_factor = 0\n"; },
     "contact.rolling_stiffness_factor", "expected > 0"},
    {"DensityZero", [](SceneText& t) { t.materials = material("0", "5e7", "0.3"); }, "materials[0].density",
     "expected > 0, got 0"},
    {"NegativeYoungsModulus", [](SceneText& t) { t.materials = material("2650", "-5e7", "0.3"); },
     "materials[0].youngs_modulus", "expected > 0, got -5e+07"},
    {"PoissonHalf", [](SceneText& t) { t.materials = material("2650", "5e7", "0.5"); }, "materials[0].poisson_ratio",
     "expected a value in (-1, 0.5), got 0.5"},
    {"PoissonMinusOne", [](SceneText& t) { t.materials = material("2650", "5e7", "-1"); }, "materials[0].poisson_ratio",
     "expected a value in (-1, 0.5), got -1"},
    {"DuplicateMaterial",
     [](SceneText& t) { t.materials += material("7980", "193e9", "0.3", "steel") + material("1", "1", "0.3"); },
     "materials[2].name", "duplicate material name \"sand\" (also materials[0])"},
    {"EmptyMaterialName", [](SceneText& t) { t.materials = material("1", "1", "0.3", ""); }, "materials[0].name",
     "expected a non-empty material name"},
    {"RestitutionZero", [](SceneText& t) { t.interaction = "restitution = 0\n"; }, "interaction.restitution",
     "expected a value in (0, 1], got 0"},
    {"RestitutionAboveOne", [](SceneText& t) { t.interaction = "restitution = 1.2\n"; }, "interaction.restitution",
     "expected a value in (0, 1], got 1.2"},
    {"NegativeFriction", [](SceneText& t) { t.interaction = "friction = -0.1\n"; }, "interaction.friction",
     "expected >= 0, got -0.1"},
    {"NegativeRollingFriction",
     [](SceneText& t) { t.tail = "[[interactions]]\nmaterials = [\"sand\", \"sand\"]\nrolling_friction = -1\n"; },
     "interactions[0].rolling_friction", "expected >= 0, got -1"},
    {"NegativeRollingDamping", [](SceneText& t) { t.interaction = "rolling_damping = -0.3\n"; },
     "interaction.rolling_damping", "expected >= 0"},
    {"NegativeSurfaceEnergy",
     [](SceneText& t) { t.tail = "[[interactions]]\nmaterials = [\"sand\", \"sand\"]\nsurface_energy = -8e-3\n"; },
     "interactions[0].surface_energy", "expected >= 0, got -0.008"},
    {"UnknownPairMaterial", [](SceneText& t) { t.tail = "[[interactions]]\nmaterials = [\"sand\", \"steel\"]\n"; },
     "interactions[0].materials", "unknown material \"steel\"; expected one of the [[materials]] names: sand"},
    {"DuplicatePair",
     [](SceneText& t) {
       t.materials += material("7980", "193e9", "0.3", "steel");
       t.tail =
           "[[interactions]]\nmaterials = [\"sand\", \"steel\"]\n[[interactions]]\nmaterials = [\"steel\", \"sand\"]\n";
     },
     "interactions[1].materials", "the pair (sand, steel) is already given by interactions[0]"},
    {"UnknownWallMaterial",
     [](SceneText& t) { t.tail = "[[walls]]\ntype = \"plane\"\nmaterial = \"glass\"\npoint = [0, 0, 0]\n"; },
     "walls[0].material", "unknown material \"glass\""},
    {"ZeroNormal",
     [](SceneText& t) {
       t.tail = "[[walls]]\ntype = \"plane\"\nmaterial = \"sand\"\npoint = [0, 0, 0]\nnormal = [0, 0, 0]\n";
     },
     "walls[0].normal", "expected a non-zero vector"},
    {"DuplicateWallName",
     [](SceneText& t) {
       t.tail =
           "[[walls]]\ntype = \"plane\"\nname = \"base\"\nmaterial = \"sand\"\npoint = [0, 0, 0]\n"
           "[[walls]]\ntype = \"plane\"\nname = \"base\"\nmaterial = \"sand\"\npoint = [0, 0, 1]\n";
     },
     "walls[1].name", "duplicate wall name \"base\" (also walls[0])"},
    {"BlockInverted",
     [](SceneText& t) {
       t.tail = "[[walls]]\ntype = \"block\"\nmaterial = \"sand\"\nlower = [0, 0, 0]\nupper = [1, 1, 0]\n";
     },
     "walls[0].upper", "expected every component > lower [0, 0, 0], got [1, 1, 0]"},
    {"CapRadiusZero", [](SceneText& t) { t.tail = rough("0", "1e-5"); }, "walls[0].cap_radius", "expected > 0, got 0"},
    {"CapSpacingZero", [](SceneText& t) { t.tail = rough("5e-5", "0"); }, "walls[0].cap_spacing",
     "expected a value in (0, sqrt(2)*cap_radius) = (0, 7.07107e-05), got 0"},
    {"CapsDoNotOverlap", [](SceneText& t) { t.tail = rough("5e-5", "1e-4"); }, "walls[0].cap_spacing",
     "expected a value in (0, sqrt(2)*cap_radius)"},
    {"NegativeJitter", [](SceneText& t) { t.tail = rough("5e-5", "6e-5", "-1e-6"); }, "walls[0].cap_jitter",
     "expected >= 0"},
    {"SegmentEndsBeforeItBegins",
     [](SceneText& t) { t.tail = kBlade + segment("t_begin = 0.01\nt_end = 0.01\nvelocity = [0, 0, 1]\n"); },
     "walls[0].motion[0].t_end", "expected > t_begin (0.01), got 0.01"},
    {"SegmentsOverlap",
     [](SceneText& t) {
       t.tail = kBlade + segment("t_begin = 0\nt_end = 0.005\nvelocity = [0, 0, 1]\n") +
                segment("t_begin = 0.004\nt_end = 0.01\nvelocity = [1, 0, 0]\n");
     },
     "walls[0].motion[1].t_begin", "expected >= 0.005, the end of motion[0]: segments must be in time order"},
    {"SegmentAfterAnOpenEnd",
     [](SceneText& t) {
       t.tail =
           kBlade + segment("t_begin = 0\nvelocity = [0, 0, 1]\n") + segment("t_begin = 1\nvelocity = [1, 0, 0]\n");
     },
     "walls[0].motion[1].t_begin", "motion[0] has no t_end and lasts forever, so no segment may follow it"},
    {"NegativeRadius", [](SceneText& t) { t.tail = particle_at("[5e-4, 5e-4, 5e-4]", "-1e-4"); }, "particles[0].radius",
     "expected > 0, got -0.0001"},
    {"RadiusWiderThanPeriod", [](SceneText& t) { t.tail = particle_at("[5e-4, 5e-4, 5e-4]", "5e-4"); },
     "particles[0].radius", "expected a diameter below the periodic y width 0.001"},
    {"UnknownParticleMaterial",
     [](SceneText& t) {
       t.tail = "[[particles]]\nposition = [5e-4, 5e-4, 5e-4]\nradius = 1e-4\nmaterial = \"Sand\"\n";
     },
     "particles[0].material", "unknown material \"Sand\"; expected one of the [[materials]] names: sand"},
    {"NegativeId", [](SceneText& t) { t.tail = kParticle + "id = -5\n"; }, "particles[0].id", "expected >= 0"},
    {"DuplicateId",
     [](SceneText& t) {
       t.tail = particle_at("[2e-4, 5e-4, 5e-4]") + "id = 4\n" + particle_at("[5e-4, 5e-4, 5e-4]") +
                particle_at("[8e-4, 5e-4, 5e-4]") + "id = 4\n";
     },
     "particles[2].id", "duplicate id 4 (also particles[0])"},
    {"OutsideInX", [](SceneText& t) { t.tail = kParticle + particle_at("[1.5e-3, 5e-4, 5e-4]"); },
     "particles[1].position", "outside the domain: x = 0.0015 is not in [0, 0.001]"},
    {"OutsideInZ", [](SceneText& t) { t.tail = particle_at("[5e-4, 5e-4, -1e-5]"); }, "particles[0].position",
     "outside the domain: z = -1e-05 is not in [0, 0.001]"},
    {"OutsideInY", [](SceneText& t) { t.tail = particle_at("[5e-4, 1e-3, 5e-4]"); }, "particles[0].position",
     "outside the domain: y = 0.001 is not in [0, 0.001) (y is periodic"},
    {"Overlapping",
     [](SceneText& t) {
       t.tail =
           particle_at("[2e-4, 5e-4, 5e-4]") + particle_at("[8e-4, 5e-4, 5e-4]") + particle_at("[3.9e-4, 5e-4, 5e-4]");
     },
     "particles[2].position", "overlaps particles[0] by 1e-05 m (10% of the smaller radius); expected at most 1%"},
    {"OverlappingAcrossThePeriodicBoundary",
     [](SceneText& t) { t.tail = particle_at("[5e-4, 5e-5, 5e-4]") + particle_at("[5e-4, 9e-4, 5e-4]"); },
     "particles[1].position", "overlaps particles[0] by 5e-05 m"},
};

std::string case_name(const ::testing::TestParamInfo<BadCase>& param) { return param.param.name; }

INSTANTIATE_TEST_SUITE_P(Format, BadScene, ::testing::ValuesIn(kFormatCases), case_name);
INSTANTIATE_TEST_SUITE_P(Missing, BadScene, ::testing::ValuesIn(kMissingCases), case_name);
INSTANTIATE_TEST_SUITE_P(Range, BadScene, ::testing::ValuesIn(kRangeCases), case_name);

// ---------------------------------------------------------------------------
// Values at the edge of their ranges are accepted.

TEST(SceneConfig, BoundaryValuesAreAccepted) {
  SceneText t;
  t.run += "time_step = 0\noutput_interval = 0\nthreads = 0\nskin = 0\n";
  t.interaction = "restitution = 1\nfriction = 0\nrolling_friction = 0\nrolling_damping = 0\nsurface_energy = 0\n";
  // On the x and z bounds, at the lower y bound; and two spheres overlapping
  // by half the 1% tolerance of the smaller radius.
  t.tail = particle_at("[0, 0, 1e-3]") + particle_at("[1e-3, 5e-4, 0]") + particle_at("[5e-4, 5e-4, 5e-4]") +
           particle_at("[5e-4, 5e-4, 7e-4]", "1.005e-4");
  EXPECT_NO_THROW(jam::load_scene_string(t.str()));
}

// ---------------------------------------------------------------------------
// validate_scene on scenes built in code.

jam::Scene lattice_scene(int n_per_side, double radius) {
  jam::Scene s;
  s.source_file = "built";
  s.run.duration = 1.0;
  s.materials.push_back({"sand", 2650, 50e6, 0.3});
  const double pitch = 2.0 * radius;  // spheres just touching
  s.domain.lower = Vec3::Zero();
  s.domain.upper = Vec3::Constant(pitch * n_per_side);
  for (int i = 0; i < n_per_side; ++i)
    for (int j = 0; j < n_per_side; ++j)
      for (int k = 0; k < n_per_side; ++k) {
        jam::ParticleSpec p;
        p.position = pitch * Vec3(i + 0.5, j + 0.5, k + 0.5);
        p.radius = radius;
        p.material = "sand";
        s.particles.push_back(p);
      }
  return s;
}

// Best of three wall times of validate_scene on s, in seconds.
double best_validate_seconds(const jam::Scene& s) {
  double best = 1e300;
  for (int r = 0; r < 3; ++r) {
    const auto start = std::chrono::steady_clock::now();
    jam::validate_scene(s);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

TEST(SceneValidate, HundredThousandTouchingParticlesValidateQuickly) {
  jam::Scene s = lattice_scene(47, 5e-5);  // 103823 particles, every neighbour in contact, periodic in y
  ASSERT_GT(s.particles.size(), 100000u);
  EXPECT_NO_THROW(jam::validate_scene(s));
#ifdef NDEBUG
  // A wall-clock bound fails on a loaded CI machine or under a sanitizer, so
  // the check is on how the time grows: 7.5x the particles must cost about
  // 7.5x (cell search, O(N)), not 56x (the all-pairs check, O(N^2)).
  // Unoptimised (Debug) builds are too slow for the timing to mean anything.
  const jam::Scene small = lattice_scene(24, 5e-5);  // 13824 particles
  const double t_small = best_validate_seconds(small);
  const double t_large = best_validate_seconds(s);
  EXPECT_LT(t_large / t_small, 25.0) << "small " << t_small << " s, large " << t_large << " s";
#endif

  s.particles[70000].position.x() += 2e-6;  // 4% of the radius into its neighbour
  try {
    jam::validate_scene(s);
    FAIL() << "overlap not found";
  } catch (const jam::ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "built: particles[72209].position: overlaps particles[70000]"));
  }
}

TEST(SceneValidate, UnnormalisedPlaneNormalIsAcceptedZeroIsNot) {
  jam::Scene s = lattice_scene(2, 1e-4);
  jam::WallSpec base;
  base.material = "sand";
  base.normal = Vec3(0, 0, 3);
  s.walls.push_back(base);
  EXPECT_NO_THROW(jam::validate_scene(s));
  s.walls[0].normal = Vec3::Zero();
  EXPECT_THROW(jam::validate_scene(s), jam::ConfigError);
}

TEST(SceneValidate, NonFiniteFieldsAreRejected) {
  jam::Scene s = lattice_scene(2, 1e-4);
  s.particles[0].velocity.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    jam::validate_scene(s);
    FAIL() << "NaN accepted";
  } catch (const jam::ConfigError& e) {
    EXPECT_EQ(e.key(), "particles[0].velocity");
    EXPECT_TRUE(contains(e.what(), "expected finite components"));
  }
  s.particles[0].velocity.y() = 0.0;
  s.materials[0].density = std::numeric_limits<double>::infinity();
  EXPECT_THROW(jam::validate_scene(s), jam::ConfigError);
}

}  // namespace test_scene_config
