#include "apps/case_settings.hpp"

#include <charconv>

#include "sim/schema/errors.hpp"

namespace jam::app {

BaseType parse_base_type(const std::string& name) {
  if (name == "rough") return BaseType::rough;
  if (name == "smooth") return BaseType::smooth;
  throw ConfigError("command line", "base", "expected rough or smooth, got '" + name + "'");
}

double setting_number(const std::string& key, const std::string& v) {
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

std::int64_t setting_integer(const std::string& key, const std::string& v) {
  long long x = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size())
    throw ConfigError("--set", key, "expected an integer, got '" + v + "'");
  return x;
}

std::pair<std::string, std::string> split_setting(const std::string& assignment, const std::string& example) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", assignment, "expected key=value, e.g. --set " + example);
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

void unknown_setting(const std::string& key, const std::vector<std::string>& keys) {
  std::string list;
  for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
  throw ConfigError("--set", key, "unknown key; expected one of " + list);
}

FrictionLimit setting_friction_limit(const std::string& key, const std::string& v) {
  const auto f = parse_friction_limit(v);
  if (!f) throw ConfigError("--set", key, "expected hertz, net, net_on_walls or offset, got '" + v + "'");
  return *f;
}

RollingLimit setting_rolling_limit(const std::string& key, const std::string& v) {
  const auto r = parse_rolling_limit(v);
  if (!r) throw ConfigError("--set", key, "expected net, hertz or offset, got '" + v + "'");
  return *r;
}

AdhesionConvention setting_adhesion_convention(const std::string& key, const std::string& v) {
  const auto a = parse_adhesion_convention(v);
  if (!a) throw ConfigError("--set", key, "expected edem or work_of_adhesion, got '" + v + "'");
  return *a;
}

}  // namespace jam::app
