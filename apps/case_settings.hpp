#pragma once
// `--set key=value` for a case struct (the spreading case, the funnel test): a
// table from each key to the field it sets, with the value checked and the
// error naming the key and what was expected. Keys are the fields' names, in SI
// units.
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sim/schema/errors.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/spreading_case.hpp"

namespace jam::app {

BaseType parse_base_type(const std::string& name);

// The parsed value of `--set key=value`, or a ConfigError naming the key.
double setting_number(const std::string& key, const std::string& value);
std::int64_t setting_integer(const std::string& key, const std::string& value);
// "key=value" split at the first '='; `example` shows the form in the error.
std::pair<std::string, std::string> split_setting(const std::string& assignment, const std::string& example);
[[noreturn]] void unknown_setting(const std::string& key, const std::vector<std::string>& keys);
FrictionLimit setting_friction_limit(const std::string& key, const std::string& value);
RollingLimit setting_rolling_limit(const std::string& key, const std::string& value);
AdhesionConvention setting_adhesion_convention(const std::string& key, const std::string& value);

template <class Case>
class SettingTable {
 public:
  using Setter = std::function<void(Case&, const std::string& key, const std::string& value)>;

  explicit SettingTable(std::string example) : example_(std::move(example)) {}

  void add(const char* key, Setter s) { m_[key] = std::move(s); }
  void real(const char* key, double Case::*f) {
    add(key, [f](Case& c, const std::string& k, const std::string& v) { c.*f = setting_number(k, v); });
  }
  void count(const char* key, int Case::*f) {
    add(key, [f](Case& c, const std::string& k, const std::string& v) {
      const std::int64_t n = setting_integer(k, v);
      if (n < 1 || n > std::numeric_limits<int>::max())
        throw ConfigError("--set", k, "expected a particle count from 1 to " +
                                          std::to_string(std::numeric_limits<int>::max()) + ", got '" + v + "'");
      c.*f = static_cast<int>(n);
    });
  }
  void seed(const char* key, std::uint64_t Case::*f) {
    add(key, [f](Case& c, const std::string& k, const std::string& v) {
      const std::int64_t s = setting_integer(k, v);
      if (s < 0) throw ConfigError("--set", k, "expected a seed >= 0, got '" + v + "'");
      c.*f = static_cast<std::uint64_t>(s);
    });
  }
  void base(const char* key, BaseType Case::*f) {
    add(key, [f](Case& c, const std::string&, const std::string& v) { c.*f = parse_base_type(v); });
  }
  // The model choices' keys: adhesion_convention, friction_limit, rolling_limit,
  // rolling_stiffness_factor.
  void contact_model(ContactModelSpec Case::*f) {
    add("adhesion_convention", [f](Case& c, const std::string& k, const std::string& v) {
      (c.*f).adhesion_convention = setting_adhesion_convention(k, v);
    });
    add("friction_limit", [f](Case& c, const std::string& k, const std::string& v) {
      (c.*f).friction_limit = setting_friction_limit(k, v);
    });
    add("rolling_limit", [f](Case& c, const std::string& k, const std::string& v) {
      (c.*f).rolling_limit = setting_rolling_limit(k, v);
    });
    add("rolling_stiffness_factor", [f](Case& c, const std::string& k, const std::string& v) {
      (c.*f).rolling_stiffness_factor = setting_number(k, v);
    });
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const auto& [name, _] : m_) k.push_back(name);
    return k;
  }
  void apply(Case& c, const std::string& assignment) const {
    const auto [key, value] = split_setting(assignment, example_);
    const auto it = m_.find(key);
    if (it == m_.end()) unknown_setting(key, keys());
    it->second(c, key, value);
  }

 private:
  std::string example_;
  std::map<std::string, Setter> m_;
};

}  // namespace jam::app
