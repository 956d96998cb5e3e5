// TOML scene files -> Scene. The format and every key are documented in
// docs/scene-format.md; this file only maps keys to fields and reports
// format-level problems (unknown keys, wrong types, missing values). Physical
// ranges and cross-references are checked afterwards by validate_scene(), so
// scenes built in code get the same checks.
#include "sim/scene/scene_toml.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/schema/errors.hpp"
#include "sim/scene/scene_validate.hpp"

namespace jam {

namespace {

using Keys = std::vector<std::string_view>;

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string join(const Keys& keys) {
  std::string out;
  for (const auto k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

// One TOML table together with its dotted path, so every message can name the
// full key (`walls[0].motion[1].t_end`). An absent table is represented by a
// null pointer and behaves as an empty one: a missing [run] then reports the
// required key inside it (`run.duration`), which is what the user must add.
class Section {
 public:
  Section(const toml::table* table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(&file) {}

  std::string key(std::string_view name) const {
    return path_.empty() ? std::string(name) : path_ + "." + std::string(name);
  }

  [[noreturn]] void fail(std::string_view name, const std::string& problem) const {
    throw ConfigError(*file_, key(name), problem);
  }

  // Called first in every section, so a misspelt key is reported as such
  // rather than as the required key it was meant to be.
  void allow_only(const Keys& allowed) const {
    if (!table_) return;
    for (const auto& [k, node] : *table_) {
      bool known = false;
      for (const auto a : allowed) known = known || k.str() == a;
      if (!known) fail(k.str(), "unknown key; expected one of " + join(allowed));
    }
  }

  const toml::node* find(std::string_view name) const { return table_ ? table_->get(name) : nullptr; }

  double number(std::string_view name, double fallback) const {
    const toml::node* n = find(name);
    return n ? to_number(*n, name) : fallback;
  }
  double required_number(std::string_view name) const { return to_number(require(name, "a number"), name); }

  Vec3 vec3(std::string_view name, const Vec3& fallback) const {
    const toml::node* n = find(name);
    return n ? to_vec3(*n, name) : fallback;
  }
  Vec3 required_vec3(std::string_view name) const { return to_vec3(require(name, "an array of 3 numbers"), name); }

  std::string string(std::string_view name, const std::string& fallback) const {
    const toml::node* n = find(name);
    return n ? to_string(*n, name) : fallback;
  }
  std::string required_string(std::string_view name) const { return to_string(require(name, "a string"), name); }

  // A required array of exactly `count` strings, e.g. a pair of material names.
  std::vector<std::string> strings(std::string_view name, std::size_t count, const std::string& what) const {
    const std::string expected = "an array of " + std::to_string(count) + " " + what;
    const toml::node& n = require(name, expected);
    const toml::array* a = n.as_array();
    if (!a) fail(name, "expected " + expected + ", got " + type_name(n));
    if (a->size() != count) fail(name, "expected " + expected + ", got an array of " + std::to_string(a->size()));
    std::vector<std::string> out;
    for (std::size_t i = 0; i < count; ++i)
      out.push_back(to_string(*a->get(i), std::string(name) + "[" + std::to_string(i) + "]"));
    return out;
  }

  bool boolean(std::string_view name, bool fallback) const {
    const toml::node* n = find(name);
    if (!n) return fallback;
    if (const auto* b = n->as_boolean()) return b->get();
    fail(name, "expected a boolean, got " + type_name(*n));
  }

  std::int64_t integer(std::string_view name, std::int64_t fallback) const {
    const toml::node* n = find(name);
    if (!n) return fallback;
    if (const auto* i = n->as_integer()) return i->get();
    fail(name, "expected an integer, got " + type_name(*n));
  }

  // Seeds are unsigned; TOML integers are signed 64-bit, so the usable range
  // is [0, 2^63).
  std::uint64_t seed(std::string_view name, std::uint64_t fallback) const {
    if (!find(name)) return fallback;
    const std::int64_t v = integer(name, 0);
    if (v < 0) fail(name, "expected an integer >= 0, got " + std::to_string(v));
    return static_cast<std::uint64_t>(v);
  }

  int int32(std::string_view name, int fallback) const {
    const std::int64_t v = integer(name, fallback);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(name, "expected an integer that fits in 32 bits, got " + std::to_string(v));
    return static_cast<int>(v);
  }

  Section table(std::string_view name) const {
    const toml::node* n = find(name);
    if (n && !n->is_table()) fail(name, "expected a table, got " + type_name(*n));
    return Section(n ? n->as_table() : nullptr, key(name), *file_);
  }

  // Both [[name]] blocks and `name = [{...}, ...]` arrive as an array of tables.
  std::vector<Section> tables(std::string_view name) const {
    std::vector<Section> out;
    const toml::node* n = find(name);
    if (!n) return out;
    const toml::array* array = n->as_array();
    if (!array) fail(name, "expected an array of tables, got " + type_name(*n));
    out.reserve(array->size());
    for (std::size_t i = 0; i < array->size(); ++i) {
      const std::string element = std::string(name) + "[" + std::to_string(i) + "]";
      const toml::node& item = *array->get(i);
      if (!item.is_table()) fail(element, "expected a table, got " + type_name(item));
      out.emplace_back(item.as_table(), key(element), *file_);
    }
    return out;
  }

 private:
  const toml::node& require(std::string_view name, const std::string& what) const {
    const toml::node* n = find(name);
    if (!n) fail(name, "missing required key; expected " + what);
    return *n;
  }

  // Integers are accepted wherever a float is expected (`duration = 1`).
  // inf and nan are valid TOML but never a meaningful scene value.
  double to_number(const toml::node& n, std::string_view name) const {
    double v = 0.0;
    if (const auto* f = n.as_floating_point())
      v = f->get();
    else if (const auto* i = n.as_integer())
      v = static_cast<double>(i->get());
    else
      fail(name, "expected a number, got " + type_name(n));
    if (!std::isfinite(v)) fail(name, "expected a finite number, got " + std::to_string(v));
    return v;
  }

  Vec3 to_vec3(const toml::node& n, std::string_view name) const {
    const toml::array* a = n.as_array();
    if (!a) fail(name, "expected an array of 3 numbers, got " + type_name(n));
    if (a->size() != 3) fail(name, "expected an array of 3 numbers, got an array of " + std::to_string(a->size()));
    Vec3 v;
    for (int c = 0; c < 3; ++c)
      v[c] = to_number(*a->get(static_cast<std::size_t>(c)), std::string(name) + "[" + std::to_string(c) + "]");
    return v;
  }

  std::string to_string(const toml::node& n, std::string_view name) const {
    if (const auto* s = n.as_string()) return s->get();
    fail(name, "expected a string, got " + type_name(n));
  }

  const toml::table* table_;
  std::string path_;
  const std::string* file_;
};

RunSpec parse_run(const Section& s) {
  s.allow_only({"time_step", "time_step_fraction", "force_time_step", "duration", "output_interval", "gravity",
                "threads", "skin", "seed"});
  RunSpec r;
  r.time_step = s.number("time_step", r.time_step);
  r.time_step_fraction = s.number("time_step_fraction", r.time_step_fraction);
  r.force_time_step = s.boolean("force_time_step", r.force_time_step);
  r.duration = s.required_number("duration");
  r.output_interval = s.number("output_interval", r.output_interval);
  r.gravity = s.vec3("gravity", r.gravity);
  r.threads = s.int32("threads", r.threads);
  r.skin = s.number("skin", r.skin);
  r.seed = s.seed("seed", r.seed);
  return r;
}

// [output.capture]: jam-triggered contact capture (capture_settings.hpp); off without it.
CaptureSettings parse_output(const Section& output) {
  output.allow_only({"capture"});
  const Section s = output.table("capture");
  s.allow_only({"interval", "sigmas", "off_sigmas", "pre", "post", "baseline_span"});
  CaptureSettings c;
  c.interval = s.number("interval", c.interval);
  c.sigmas = s.number("sigmas", c.sigmas);
  c.off_sigmas = s.number("off_sigmas", c.off_sigmas);
  c.pre = s.number("pre", c.pre);
  c.post = s.number("post", c.post);
  c.baseline_span = s.number("baseline_span", c.baseline_span);
  return c;
}

DomainSpec parse_domain(const Section& s) {
  s.allow_only({"lower", "upper"});
  DomainSpec d;
  d.lower = s.required_vec3("lower");
  d.upper = s.required_vec3("upper");
  return d;
}

ContactModelSpec parse_contact(const Section& s) {
  s.allow_only({"adhesion_convention", "rolling_stiffness_factor", "friction_limit", "rolling_limit"});
  ContactModelSpec c;
  const std::string convention = s.string("adhesion_convention", adhesion_convention_name(c.adhesion_convention));
  if (const auto a = parse_adhesion_convention(convention))
    c.adhesion_convention = *a;
  else
    s.fail("adhesion_convention", "expected \"edem\" or \"work_of_adhesion\", got \"" + convention + "\"");
  c.rolling_stiffness_factor = s.number("rolling_stiffness_factor", c.rolling_stiffness_factor);
  const std::string limit = s.string("friction_limit", friction_limit_name(c.friction_limit));
  if (const auto f = parse_friction_limit(limit))
    c.friction_limit = *f;
  else
    s.fail("friction_limit", "expected \"hertz\", \"net\", \"net_on_walls\" or \"offset\", got \"" + limit + "\"");
  const std::string rolling = s.string("rolling_limit", rolling_limit_name(c.rolling_limit));
  if (const auto r = parse_rolling_limit(rolling))
    c.rolling_limit = *r;
  else
    s.fail("rolling_limit", "expected \"net\", \"hertz\" or \"offset\", got \"" + rolling + "\"");
  return c;
}

MaterialSpec parse_material(const Section& s) {
  s.allow_only({"name", "density", "youngs_modulus", "poisson_ratio"});
  MaterialSpec m;
  m.name = s.required_string("name");
  m.density = s.required_number("density");
  m.youngs_modulus = s.required_number("youngs_modulus");
  m.poisson_ratio = s.required_number("poisson_ratio");
  return m;
}

Keys interaction_keys() { return {"friction", "restitution", "rolling_friction", "rolling_damping", "surface_energy"}; }

// Overwrites only the keys present, so a pair inherits the rest from `base`.
InteractionSpec parse_interaction_values(const Section& s, InteractionSpec base) {
  base.friction = s.number("friction", base.friction);
  base.restitution = s.number("restitution", base.restitution);
  base.rolling_friction = s.number("rolling_friction", base.rolling_friction);
  base.rolling_damping = s.number("rolling_damping", base.rolling_damping);
  base.surface_energy = s.number("surface_energy", base.surface_energy);
  return base;
}

InteractionSpec parse_default_interaction(const Section& s) {
  s.allow_only(interaction_keys());
  return parse_interaction_values(s, InteractionSpec{});
}

InteractionSpec parse_pair_interaction(const Section& s, const InteractionSpec& fallback) {
  Keys allowed = interaction_keys();
  allowed.insert(allowed.begin(), "materials");
  s.allow_only(allowed);

  const auto names = s.strings("materials", 2, "material names");
  InteractionSpec pair = parse_interaction_values(s, fallback);
  pair.material_a = names[0];
  pair.material_b = names[1];
  return pair;
}

PathSegment parse_segment(const Section& s) {
  s.allow_only({"t_begin", "t_end", "velocity", "velocity_end"});
  PathSegment seg;
  seg.t_begin = s.required_number("t_begin");
  seg.t_end = s.number("t_end", seg.t_end);  // absent: the segment never ends
  seg.v_begin = s.required_vec3("velocity");
  seg.v_end = s.vec3("velocity_end", seg.v_begin);  // absent: constant velocity
  return seg;
}

WallKind parse_wall_kind(const Section& s) {
  const Keys kinds = {"plane", "block", "rough_plane", "cone"};
  if (!s.find("type")) s.fail("type", "missing required key; expected one of " + join(kinds));
  const std::string type = s.string("type", "");
  if (type == "plane") return WallKind::plane;
  if (type == "block") return WallKind::block;
  if (type == "rough_plane") return WallKind::rough_plane;
  if (type == "cone") return WallKind::cone;
  s.fail("type", "expected one of " + join(kinds) + ", got \"" + type + "\"");
}

// The allowed keys depend on the type, so `type` is read before the unknown-key
// check and the message lists only the keys that make sense for this wall.
WallSpec parse_wall(const Section& s) {
  WallSpec wall;
  wall.kind = parse_wall_kind(s);
  Keys allowed = {"type", "name", "material"};
  switch (wall.kind) {
    case WallKind::plane: allowed.insert(allowed.end(), {"point", "normal"}); break;
    case WallKind::block: allowed.insert(allowed.end(), {"lower", "upper", "motion"}); break;
    case WallKind::rough_plane:
      allowed.insert(allowed.end(), {"top_z", "cap_radius", "cap_spacing", "cap_jitter", "cap_seed"});
      break;
    case WallKind::cone:
      allowed.insert(allowed.end(), {"point", "lower_radius", "upper_radius", "height", "motion"});
      break;
  }
  s.allow_only(allowed);

  wall.name = s.string("name", "");
  wall.material = s.required_string("material");
  switch (wall.kind) {
    case WallKind::plane: {
      wall.point = s.required_vec3("point");
      wall.normal = s.vec3("normal", wall.normal);
      // A zero normal is left for validate_scene to report.
      if (wall.normal.norm() > 0.0) wall.normal.normalize();
      break;
    }
    case WallKind::block:
      wall.lower = s.required_vec3("lower");
      wall.upper = s.required_vec3("upper");
      for (const Section& seg : s.tables("motion")) wall.motion.segments.push_back(parse_segment(seg));
      break;
    case WallKind::rough_plane:
      wall.top_z = s.number("top_z", wall.top_z);
      wall.cap_radius = s.required_number("cap_radius");
      wall.cap_spacing = s.required_number("cap_spacing");
      wall.cap_jitter = s.number("cap_jitter", wall.cap_jitter);
      wall.cap_seed = s.seed("cap_seed", wall.cap_seed);
      break;
    case WallKind::cone:
      wall.point = s.required_vec3("point");
      wall.lower_radius = s.required_number("lower_radius");
      wall.upper_radius = s.required_number("upper_radius");
      wall.height = s.required_number("height");
      for (const Section& seg : s.tables("motion")) wall.motion.segments.push_back(parse_segment(seg));
      break;
  }
  return wall;
}

ParticleSpec parse_particle(const Section& s) {
  s.allow_only({"id", "position", "velocity", "angular_velocity", "radius", "material"});
  ParticleSpec p;
  p.id = s.integer("id", p.id);
  p.position = s.required_vec3("position");
  p.velocity = s.vec3("velocity", p.velocity);
  p.angular_velocity = s.vec3("angular_velocity", p.angular_velocity);
  p.radius = s.required_number("radius");
  p.material = s.required_string("material");
  return p;
}

Scene parse_scene(const toml::table& root, const std::string& file) {
  const Section top(&root, "", file);
  top.allow_only({"run", "output", "domain", "contact", "materials", "interaction", "interactions", "walls", "particles"});
  Scene scene;
  scene.run = parse_run(top.table("run"));
  scene.capture = parse_output(top.table("output"));
  scene.domain = parse_domain(top.table("domain"));
  scene.contact = parse_contact(top.table("contact"));
  for (const Section& m : top.tables("materials")) scene.materials.push_back(parse_material(m));
  scene.default_interaction = parse_default_interaction(top.table("interaction"));
  for (const Section& i : top.tables("interactions"))
    scene.interactions.push_back(parse_pair_interaction(i, scene.default_interaction));
  for (const Section& wall : top.tables("walls")) scene.walls.push_back(parse_wall(wall));
  const auto particles = top.tables("particles");
  scene.particles.reserve(particles.size());
  for (const Section& p : particles) scene.particles.push_back(parse_particle(p));
  return scene;
}

toml::table parse_toml(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(name, "line " + std::to_string(where.line) + ", column " + std::to_string(where.column),
                      std::string(e.description()));
  }
}

}  // namespace

Scene load_scene_string(const std::string& text, const std::string& name) {
  Scene scene = parse_scene(parse_toml(text, name), name);
  scene.source_file = name;
  scene.source_text = text;
  validate_scene(scene);
  return scene;
}

Scene load_scene_file(const std::string& path) {
  // A directory opens as a stream on Linux and then reads as empty.
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) throw IoError("cannot open scene file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError("cannot read scene file '" + path + "'");
  return load_scene_string(text.str(), path);
}

}  // namespace jam
