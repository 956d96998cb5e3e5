#include "apps/case_options.hpp"

#include <charconv>
#include <functional>
#include <limits>
#include <map>

#include "apps/shell_text.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::app {

namespace {

double to_double(const std::string& key, const std::string& v) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty()) throw ConfigError("--set", key, "expected a number in SI units, got '" + v + "'");
  return x;
}

long long to_int(const std::string& key, const std::string& v) {
  long long x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size())
    throw ConfigError("--set", key, "expected an integer, got '" + v + "'");
  return x;
}

using Setter = std::function<void(SpreadingCase&, const std::string&, const std::string&)>;

const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> m = [] {
    std::map<std::string, Setter> s;
    const auto real = [&](const char* key, double SpreadingCase::*field) {
      s[key] = [field](SpreadingCase& c, const std::string& k, const std::string& v) { c.*field = to_double(k, v); };
    };
    real("width", &SpreadingCase::width);
    real("gap_height", &SpreadingCase::gap_height);
    real("cap_radius", &SpreadingCase::cap_radius);
    real("cap_spacing", &SpreadingCase::cap_spacing);
    real("blade_thickness", &SpreadingCase::blade_thickness);
    real("spread_length", &SpreadingCase::spread_length);
    real("base_length", &SpreadingCase::base_length);
    real("heap_length", &SpreadingCase::heap_length);
    real("settle_time", &SpreadingCase::settle_time);
    real("lift_time", &SpreadingCase::lift_time);
    real("accel_time", &SpreadingCase::accel_time);
    real("blade_speed", &SpreadingCase::blade_speed);
    real("blade_youngs_modulus", &SpreadingCase::blade_youngs_modulus);
    real("blade_poisson_ratio", &SpreadingCase::blade_poisson_ratio);
    real("blade_density", &SpreadingCase::blade_density);
    real("friction", &SpreadingCase::friction);
    real("blade_friction", &SpreadingCase::blade_friction);
    real("restitution", &SpreadingCase::restitution);
    real("rolling_friction", &SpreadingCase::rolling_friction);
    real("rolling_damping", &SpreadingCase::rolling_damping);
    real("surface_energy", &SpreadingCase::surface_energy);
    real("frame_interval", &SpreadingCase::frame_interval);
    real("contact_interval", &SpreadingCase::contact_interval);
    real("contact_region", &SpreadingCase::contact_region);
    real("full_contact_interval", &SpreadingCase::full_contact_interval);
    real("signal_interval", &SpreadingCase::signal_interval);
    s["heap_particles"] = [](SpreadingCase& c, const std::string& k, const std::string& v) {
      const std::int64_t n = to_int(k, v);
      if (n < 1 || n > std::numeric_limits<int>::max())
        throw ConfigError("--set", k, "expected a particle count from 1 to " +
                                          std::to_string(std::numeric_limits<int>::max()) + ", got '" + v + "'");
      c.heap_particles = static_cast<int>(n);
    };
    s["seed"] = [](SpreadingCase& c, const std::string& k, const std::string& v) {
      const std::int64_t seed = to_int(k, v);
      if (seed < 0) throw ConfigError("--set", k, "expected a seed >= 0, got '" + v + "'");
      c.seed = static_cast<std::uint64_t>(seed);
    };
    s["base"] = [](SpreadingCase& c, const std::string&, const std::string& v) { c.base = parse_base_type(v); };
    s["friction_limit"] = [](SpreadingCase& c, const std::string& k, const std::string& v) {
      const auto f = parse_friction_limit(v);
      if (!f) throw ConfigError("--set", k, "expected hertz, net, net_on_walls or offset, got '" + v + "'");
      c.friction_limit = *f;
    };
    s["rolling_limit"] = [](SpreadingCase& c, const std::string& k, const std::string& v) {
      const auto r = parse_rolling_limit(v);
      if (!r) throw ConfigError("--set", k, "expected net, hertz or offset, got '" + v + "'");
      c.rolling_limit = *r;
    };
    return s;
  }();
  return m;
}

}  // namespace

BaseType parse_base_type(const std::string& name) {
  if (name == "rough") return BaseType::rough;
  if (name == "smooth") return BaseType::smooth;
  throw ConfigError("command line", "base", "expected rough or smooth, got '" + name + "'");
}

std::vector<std::string> case_setting_keys() {
  std::vector<std::string> k;
  for (const auto& [name, _] : setters()) k.push_back(name);
  return k;
}

void apply_case_setting(SpreadingCase& c, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", assignment, "expected key=value, e.g. --set gap_height=400e-6");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const auto it = setters().find(key);
  if (it == setters().end()) {
    std::string keys;
    for (const auto& k : case_setting_keys()) keys += (keys.empty() ? "" : ", ") + k;
    throw ConfigError("--set", key, "unknown key; expected one of " + keys);
  }
  it->second(c, key, value);
}

SpreadingCase spreading_case_from(const std::string& preset, double gap, const std::string& base,
                                  const std::vector<std::string>& sets) {
  SpreadingCase c = spreading_preset(preset);
  if (gap != 0.0) c.gap_height = gap;
  if (!base.empty()) c.base = parse_base_type(base);
  for (const auto& s : sets) apply_case_setting(c, s);
  return c;
}

std::string case_option_words(const std::string& preset, double gap, const std::string& base,
                              const std::vector<std::string>& sets) {
  std::string words = "--preset " + shell_word(preset);
  if (gap != 0.0) words += " --gap " + shell_word(schema::number_text(gap));
  if (!base.empty()) words += " --base " + shell_word(base);
  for (const auto& s : sets) words += " --set " + shell_word(s);
  return words;
}

}  // namespace jam::app
