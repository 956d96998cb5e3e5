#include "apps/case_options.hpp"

#include <initializer_list>
#include <utility>

#include "apps/case_settings.hpp"
#include "apps/shell_text.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/io_message.hpp"

namespace jam::app {

namespace {

const SettingTable<SpreadingCase>& table() {
  static const SettingTable<SpreadingCase> t = [] {
    SettingTable<SpreadingCase> s("gap_height=400e-6");
    for (const auto& [key, field] : std::initializer_list<std::pair<const char*, double SpreadingCase::*>>{
             {"width", &SpreadingCase::width},
             {"gap_height", &SpreadingCase::gap_height},
             {"cap_radius", &SpreadingCase::cap_radius},
             {"cap_spacing", &SpreadingCase::cap_spacing},
             {"blade_thickness", &SpreadingCase::blade_thickness},
             {"spread_length", &SpreadingCase::spread_length},
             {"base_length", &SpreadingCase::base_length},
             {"heap_length", &SpreadingCase::heap_length},
             {"settle_time", &SpreadingCase::settle_time},
             {"lift_time", &SpreadingCase::lift_time},
             {"accel_time", &SpreadingCase::accel_time},
             {"blade_speed", &SpreadingCase::blade_speed},
             {"blade_youngs_modulus", &SpreadingCase::blade_youngs_modulus},
             {"blade_poisson_ratio", &SpreadingCase::blade_poisson_ratio},
             {"blade_density", &SpreadingCase::blade_density},
             {"friction", &SpreadingCase::friction},
             {"blade_friction", &SpreadingCase::blade_friction},
             {"restitution", &SpreadingCase::restitution},
             {"rolling_friction", &SpreadingCase::rolling_friction},
             {"rolling_damping", &SpreadingCase::rolling_damping},
             {"surface_energy", &SpreadingCase::surface_energy},
             {"frame_interval", &SpreadingCase::frame_interval},
             {"contact_interval", &SpreadingCase::contact_interval},
             {"contact_region", &SpreadingCase::contact_region},
             {"full_contact_interval", &SpreadingCase::full_contact_interval},
             {"signal_interval", &SpreadingCase::signal_interval},
             {"capture_interval", &SpreadingCase::capture_interval},
             {"capture_sigmas", &SpreadingCase::capture_sigmas},
             {"capture_off_sigmas", &SpreadingCase::capture_off_sigmas},
             {"capture_pre", &SpreadingCase::capture_pre},
             {"capture_post", &SpreadingCase::capture_post},
             {"capture_baseline_span", &SpreadingCase::capture_baseline_span},
             {"time_step_fraction", &SpreadingCase::time_step_fraction},
             {"skin", &SpreadingCase::skin}})
      s.real(key, field);
    s.count("heap_particles", &SpreadingCase::heap_particles);
    s.seed("seed", &SpreadingCase::seed);
    s.base("base", &SpreadingCase::base);
    s.contact_model(&SpreadingCase::contact);
    return s;
  }();
  return t;
}

}  // namespace

std::vector<std::string> case_setting_keys() { return table().keys(); }

void apply_case_setting(SpreadingCase& c, const std::string& assignment) { table().apply(c, assignment); }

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
