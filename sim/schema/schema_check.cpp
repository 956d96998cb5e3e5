// The rules of dump-schema.md as code. Shapes are written as patterns of named sizes
// ({"T", "N", "3"}): the first dataset that shows a size binds its name, every later one
// must agree, and a mismatch names both datasets, so "velocity has 4 frames, position 5"
// reads as such instead of as two unrelated numbers.
#include "sim/schema/schema_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <utility>

#include "sim/schema/io_message.hpp"
#include "sim/schema/schema.hpp"

namespace jam::schema {
namespace {

enum class Want { float64, floating, integer };
enum class UnitRule { none, required, if_present };

const char* want_text(Want want) {
  switch (want) {
    case Want::float64:
      return "a float64";
    case Want::floating:
      return "a float64 (or float32)";
    case Want::integer:
      return "an integer";
  }
  return "?";
}

bool type_ok(h5::Type t, Want want) {
  switch (want) {
    case Want::float64:
      return t == h5::Type::float64;
    case Want::floating:
      return t == h5::Type::float64 || t == h5::Type::float32;
    case Want::integer:
      return t == h5::Type::int64 || t == h5::Type::int32 || t == h5::Type::other_integer;
  }
  return false;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

// Splits "<file>: <object>: expected <e>, got <g>" (the IoError text of the h5 layer)
// back into a Problem, so a failure deep in a read lands in the report like any finding.
Problem problem_from_error(const std::string& file, const std::string& what) {
  std::string rest = what;
  if (rest.rfind(file + ": ", 0) == 0) rest = rest.substr(file.size() + 2);
  const auto e = rest.find(": expected ");
  if (e == std::string::npos) return {"/", "a readable file", rest};
  const std::string object = rest.substr(0, e);
  const std::string tail = rest.substr(e + 11);
  const auto g = tail.find(", got ");
  if (g == std::string::npos) return {object, tail, "an error"};
  return {object, tail.substr(0, g), tail.substr(g + 6)};
}

class Checker {
 public:
  Checker(const h5::File& f, SchemaReport& r) : f_(f), r_(r) {}

  void run() {
    guarded([&] { h5md(); });
    guarded([&] { particles(); });
    if (f_.exists(contacts)) guarded([&] { contacts_group(); });
    if (f_.exists(timeseries)) guarded([&] { timeseries_group(); });
    if (f_.exists(parameters)) guarded([&] { parameters_group(); });
    r_.has_observables = f_.exists(observables) && f_.is_group(observables);
  }

 private:
  const h5::File& f_;
  SchemaReport& r_;
  // Named sizes: name -> (value, the dataset that first showed it).
  std::map<std::string, std::pair<std::size_t, std::string>> sizes_;

  template <class Fn>
  void guarded(Fn&& fn) {
    try {
      fn();
    } catch (const IoError& e) {
      r_.problems.push_back(problem_from_error(r_.path, e.what()));
    }
  }

  void problem(const std::string& object, const std::string& expected, const std::string& got) {
    r_.problems.push_back({object, expected, got});
  }

  std::size_t size_of(const std::string& name) const {
    const auto it = sizes_.find(name);
    return it == sizes_.end() ? 0 : it->second.first;
  }

  bool group(const std::string& path, bool required) {
    if (!f_.exists(path)) {
      if (required) problem(path, "a group", "nothing (missing required group)");
      return false;
    }
    if (!f_.is_group(path)) {
      problem(path, "a group", "a dataset");
      return false;
    }
    return true;
  }

  std::optional<std::string> string_attr(const std::string& object, const char* name,
                                         bool required) {
    const std::string label = object + " attr " + name;
    if (!f_.has_attribute(object, name)) {
      if (required) problem(label, "a string attribute", "no such attribute");
      return std::nullopt;
    }
    if (f_.attribute_type(object, name) != h5::Type::string) {
      problem(label, "a string attribute", h5::type_name(f_.attribute_type(object, name)));
      return std::nullopt;
    }
    return f_.read_string_attribute(object, name);
  }

  // Text of a shape pattern with the sizes already known: "[T, N, 3] (T = 5 from ...)".
  std::string pattern_text(const std::vector<std::string>& pattern) const {
    std::vector<std::string> known;
    for (const auto& p : pattern) {
      const std::string base = p.ends_with("+1") ? p.substr(0, p.size() - 2) : p;
      const auto it = sizes_.find(base);
      if (it != sizes_.end()) {
        known.push_back(base + " = " + std::to_string(it->second.first) + " from " +
                        it->second.second);
      }
    }
    std::string s = "[" + join(pattern, ", ") + "]";
    if (!known.empty()) s += " (" + join(known, ", ") + ")";
    return s;
  }

  bool match(const std::string& path, const h5::Shape& shape,
             const std::vector<std::string>& pattern, Want want) {
    const std::string expected =
        std::string(want_text(want)) + " dataset of shape " + pattern_text(pattern);
    if (shape.size() != pattern.size()) {
      problem(path, expected, "shape " + h5::shape_text(shape));
      return false;
    }
    std::map<std::string, std::pair<std::size_t, std::string>> bound;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      const std::string& p = pattern[i];
      if (!p.empty() && std::isdigit(static_cast<unsigned char>(p[0]))) {
        if (shape[i] != std::stoul(p)) {
          problem(path, expected, "shape " + h5::shape_text(shape));
          return false;
        }
        continue;
      }
      const bool plus_one = p.ends_with("+1");
      const std::string base = plus_one ? p.substr(0, p.size() - 2) : p;
      if (plus_one && shape[i] == 0) {
        problem(path, expected, "shape " + h5::shape_text(shape));
        return false;
      }
      const std::size_t value = plus_one ? shape[i] - 1 : shape[i];
      const auto it = sizes_.find(base);
      if (it != sizes_.end() && it->second.first != value) {
        problem(path, expected, "shape " + h5::shape_text(shape));
        return false;
      }
      const auto b = bound.find(base);
      if (b != bound.end() && b->second.first != value) {
        problem(path, expected, "shape " + h5::shape_text(shape));
        return false;
      }
      bound.emplace(base, std::make_pair(value, path));
    }
    for (auto& [name, v] : bound) sizes_.emplace(name, v);
    return true;
  }

  void unit(const std::string& path, const char* want_unit, UnitRule rule) {
    if (rule == UnitRule::none) return;
    if (!f_.has_attribute(path, unit_attr)) {
      if (rule == UnitRule::required) {
        problem(path, std::string("unit ") + quoted(want_unit), "no unit attribute");
      }
      return;
    }
    if (f_.attribute_type(path, unit_attr) != h5::Type::string) {
      problem(path, std::string("unit ") + quoted(want_unit),
              std::string("a ") + h5::type_name(f_.attribute_type(path, unit_attr)) +
                  " unit attribute");
      return;
    }
    const std::string got = f_.read_string_attribute(path, unit_attr);
    if (got != want_unit)
      problem(path, std::string("unit ") + quoted(want_unit), "unit " + quoted(got));
  }

  // A dataset of the right type and shape (and unit); its shape when usable.
  std::optional<h5::Shape> dataset(const std::string& path, Want want,
                                   const std::vector<std::string>& pattern,
                                   const char* want_unit = nullptr,
                                   UnitRule rule = UnitRule::none) {
    const std::string expected =
        std::string(want_text(want)) + " dataset of shape " + pattern_text(pattern);
    if (!f_.exists(path)) {
      problem(path, expected, "nothing (missing required dataset)");
      return std::nullopt;
    }
    if (!f_.is_dataset(path)) {
      problem(path, expected, "a group");
      return std::nullopt;
    }
    const h5::Type t = f_.dataset_type(path);
    if (!type_ok(t, want)) {
      problem(path, expected, std::string("a ") + h5::type_name(t) + " dataset");
      return std::nullopt;
    }
    const h5::Shape shape = f_.shape(path);
    if (!match(path, shape, pattern, want)) return std::nullopt;
    if (want_unit != nullptr) unit(path, want_unit, rule);
    return shape;
  }

  // Times must be finite and strictly increasing: the analyses search and difference them.
  std::vector<double> times(const std::string& path) {
    std::vector<double> t = f_.read_doubles(path);
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!std::isfinite(t[k])) {
        problem(path, "finite times", "time[" + std::to_string(k) + "] = " + number_text(t[k]));
        return {};
      }
      if (k > 0 && !(t[k] > t[k - 1])) {
        problem(path, "strictly increasing times (non-monotonic time)",
                "time[" + std::to_string(k) + "] = " + number_text(t[k]) + " after time[" +
                    std::to_string(k - 1) + "] = " + number_text(t[k - 1]));
        return {};
      }
    }
    return t;
  }

  // Elements sampled together carry the same clock (H5MD shares it by hard links; a
  // converter may write copies, which must then agree).
  void same_times(const std::string& path, const std::vector<double>& reference,
                  const std::string& reference_path) {
    if (path == reference_path) return;
    const std::vector<double> t = f_.read_doubles(path);
    for (std::size_t k = 0; k < std::min(t.size(), reference.size()); ++k) {
      if (t[k] != reference[k]) {
        problem(path, "the same times as " + reference_path + " (elements sampled together)",
                "time[" + std::to_string(k) + "] = " + number_text(t[k]) + " vs " +
                    number_text(reference[k]));
        return;
      }
    }
  }

  // An H5MD time-dependent element: group with step [T], time [T] (s) and value [T, ...].
  bool element(const std::string& group_path, Want want, const std::vector<std::string>& pattern,
               const char* want_unit) {
    if (!group(group_path, true)) return false;
    const std::string& t = pattern.front();
    bool ok = dataset(group_path + "/" + step, Want::integer, {t}).has_value();
    ok = dataset(group_path + "/" + time, Want::float64, {t}, unit_s, UnitRule::required)
             .has_value() &&
         ok;
    ok = dataset(group_path + "/" + value, want, pattern, want_unit,
                 want_unit != nullptr ? UnitRule::required : UnitRule::none)
             .has_value() &&
         ok;
    return ok;
  }

  void h5md() {
    if (!group(schema::h5md, true)) return;
    const std::string label = std::string(schema::h5md) + " attr " + version_attr;
    const std::string expected =
        "int[2] {" + std::to_string(h5md_version[0]) + ", " + std::to_string(h5md_version[1]) + "}";
    if (!f_.has_attribute(schema::h5md, version_attr)) {
      problem(label, expected, "no such attribute");
    } else if (f_.attribute_type(schema::h5md, version_attr) == h5::Type::string) {
      problem(label, expected, "a string attribute");
    } else {
      const auto v = f_.read_ints_attribute(schema::h5md, version_attr);
      if (v.size() != 2 || v[0] != h5md_version[0] || v[1] != h5md_version[1]) {
        std::vector<std::string> parts;
        for (auto x : v) parts.push_back(std::to_string(x));
        problem(label, expected, "{" + join(parts, ", ") + "}");
      }
    }
    if (group(h5md_author, true)) string_attr(h5md_author, name_attr, true);
    if (group(h5md_creator, true)) string_attr(h5md_creator, name_attr, true);
  }

  void particles() {
    if (!group(schema::particles, true)) return;
    for (const auto& child : f_.children(schema::particles)) {
      if (child != grains_name) {
        problem(std::string(schema::particles) + "/" + child,
                "only the group grains under /particles", "another object");
      }
    }
    if (!group(grains, true)) return;
    // Frames first: they fix T and N for the box and the per-slot datasets.
    const bool pos = element(position, Want::float64, {"T", "N", "3"}, unit_m);
    const bool vel = element(velocity, Want::floating, {"T", "N", "3"}, unit_m_per_s);
    const bool ang = element(angular_velocity, Want::floating, {"T", "N", "3"}, unit_rad_per_s);
    const bool ids = element(id, Want::integer, {"T", "N"}, nullptr);
    dataset(radius, Want::float64, {"N"}, unit_m, UnitRule::required);
    dataset(species, Want::integer, {"N"});
    r_.particle_frames = size_of("T");
    r_.slots = size_of("N");
    if (pos) {
      const std::string ref = std::string(position) + "/" + time;
      const auto t = times(ref);
      if (!t.empty()) {
        if (vel) same_times(std::string(velocity) + "/" + time, t, ref);
        if (ang) same_times(std::string(angular_velocity) + "/" + time, t, ref);
        if (ids) same_times(std::string(id) + "/" + time, t, ref);
      }
    }
    box_group();
  }

  void box_group() {
    if (!group(box, true)) return;
    const std::string dim_label = std::string(box) + " attr " + dimension_attr;
    if (!f_.has_attribute(box, dimension_attr)) {
      problem(dim_label, "the integer 3", "no such attribute");
    } else if (f_.attribute_type(box, dimension_attr) == h5::Type::string ||
               f_.read_doubles_attribute(box, dimension_attr) != std::vector<double>{3.0}) {
      problem(dim_label, "the integer 3", "another value");
    }
    const std::string b_label = std::string(box) + " attr " + boundary_attr;
    if (!f_.has_attribute(box, boundary_attr)) {
      problem(b_label, "3 strings, each \"none\" or \"periodic\"", "no such attribute");
    } else if (f_.attribute_type(box, boundary_attr) != h5::Type::string) {
      problem(b_label, "3 strings, each \"none\" or \"periodic\"", "a numeric attribute");
    } else {
      const auto b = f_.read_strings_attribute(box, boundary_attr);
      const bool ok = b.size() == 3 && std::all_of(b.begin(), b.end(), [](const std::string& s) {
                        return s == boundary_none || s == boundary_periodic;
                      });
      if (!ok)
        problem(b_label, "3 strings, each \"none\" or \"periodic\"", "[" + join(b, ", ") + "]");
    }
    // The schema's edges are time-dependent; H5MD also allows a fixed [3] dataset for a box
    // that never changes, which converters may write.
    if (f_.exists(box_edges) && f_.is_dataset(box_edges)) {
      if (dataset(box_edges, Want::float64, {"3"}, unit_m, UnitRule::required)) r_.box_frames = 1;
    } else if (element(box_edges, Want::float64, {"T_box", "3"}, unit_m)) {
      r_.box_frames = size_of("T_box");
      times(std::string(box_edges) + "/" + time);
      if (r_.box_frames == 0 && r_.particle_frames > 0) {
        problem(std::string(box_edges) + "/" + value, "at least one row of box edges", "none");
      }
    }
    dataset(box_origin, Want::float64, {"3"}, unit_m, UnitRule::if_present);
  }

  void contacts_group() {
    r_.has_contacts = group(contacts, false);
    if (!r_.has_contacts) return;
    const bool st = dataset(contacts_step, Want::integer, {"C"}).has_value();
    const bool ti =
        dataset(contacts_time, Want::float64, {"C"}, unit_s, UnitRule::required).has_value();
    const bool of = dataset(contacts_offset, Want::integer, {"C+1"}).has_value();
    dataset(contacts_pair, Want::integer, {"M", "2"});
    dataset(contacts_normal_force, Want::floating, {"M", "3"}, unit_N, UnitRule::if_present);
    dataset(contacts_tangential_force, Want::floating, {"M", "3"}, unit_N, UnitRule::if_present);
    dataset(contacts_point, Want::float64, {"M", "3"}, unit_m, UnitRule::if_present);
    dataset(contacts_overlap, Want::float64, {"M"}, unit_m, UnitRule::if_present);
    r_.contact_frames = size_of("C");
    r_.contact_rows = size_of("M");
    if (st && ti) times(contacts_time);
    if (of) offsets();
  }

  void offsets() {
    const auto o = f_.read_ints(contacts_offset);
    const auto m = static_cast<std::int64_t>(size_of("M"));
    if (o.empty()) return;
    if (o.front() != 0) {
      problem(contacts_offset, "offset[0] = 0", "offset[0] = " + std::to_string(o.front()));
      return;
    }
    for (std::size_t k = 1; k < o.size(); ++k) {
      if (o[k] < o[k - 1]) {
        problem(contacts_offset, "non-decreasing offsets",
                "offset[" + std::to_string(k) + "] = " + std::to_string(o[k]) + " after " +
                    std::to_string(o[k - 1]));
        return;
      }
    }
    if (sizes_.count("M") != 0 && o.back() != m) {
      problem(contacts_offset, "offset[C] = M = " + std::to_string(m) + " (rows of /contacts/pair)",
              "offset[" + std::to_string(o.size() - 1) + "] = " + std::to_string(o.back()));
    }
  }

  void timeseries_group() {
    r_.has_timeseries = group(timeseries, false);
    if (!r_.has_timeseries) return;
    struct Signal {
      const char* path;
      const char* unit;
    };
    const Signal signals[] = {
        {base_force, unit_N}, {blade_force, unit_N}, {blade_position, unit_m}};
    // The group's clock when it has one (the schema's layout), else the first element's.
    std::vector<double> reference;
    std::string reference_path;
    if (f_.exists(timeseries_time) &&
        dataset(timeseries_time, Want::float64, {"S"}, unit_s, UnitRule::required)) {
      reference_path = timeseries_time;
      reference = times(timeseries_time);
    }
    for (const auto& s : signals) {
      if (!group(s.path, true)) continue;
      // The element's own step/time (H5MD; hard links to the group's), else the group's.
      const std::string own_time = std::string(s.path) + "/" + time;
      const std::string own_step = std::string(s.path) + "/" + step;
      const std::string t_path = f_.exists(own_time) ? own_time : std::string(timeseries_time);
      const std::string s_path = f_.exists(own_step) ? own_step : std::string(timeseries_step);
      const bool st = dataset(s_path, Want::integer, {"S"}).has_value();
      const bool ti = dataset(t_path, Want::float64, {"S"}, unit_s, UnitRule::required).has_value();
      dataset(std::string(s.path) + "/" + value, Want::float64, {"S", "3"}, s.unit,
              UnitRule::required);
      if (!(st && ti)) continue;
      if (reference_path.empty()) {
        reference_path = t_path;
        reference = times(t_path);
      } else if (!reference.empty()) {
        same_times(t_path, reference, reference_path);
      }
    }
    r_.timeseries_time = reference_path;
    r_.samples = size_of("S");
  }

  void parameters_group() {
    r_.has_parameters = group(parameters, false);
    if (!r_.has_parameters) return;
    auto label = [](const char* name) { return std::string(parameters) + " attr " + name; };
    for (const char* name : numeric_parameters) {
      if (!f_.has_attribute(parameters, name)) {
        r_.missing_parameters.emplace_back(name);
        continue;
      }
      const h5::Type t = f_.attribute_type(parameters, name);
      if (t == h5::Type::string || t == h5::Type::other) {
        problem(label(name), "a number (SI)", std::string("a ") + h5::type_name(t) + " attribute");
      } else if (f_.attribute_size(parameters, name) != 1) {
        problem(label(name), "a single number (SI)",
                std::to_string(f_.attribute_size(parameters, name)) + " values");
      }
    }
    if (!f_.has_attribute(parameters, param::seed)) {
      r_.missing_parameters.emplace_back(param::seed);
    } else {
      const h5::Type t = f_.attribute_type(parameters, param::seed);
      if (t != h5::Type::int64 && t != h5::Type::int32 && t != h5::Type::other_integer) {
        problem(label(param::seed), "an integer",
                std::string("a ") + h5::type_name(t) + " attribute");
      }
    }
    for (const char* name : text_parameters) {
      if (!f_.has_attribute(parameters, name)) {
        r_.missing_parameters.emplace_back(name);
        continue;
      }
      const auto v = string_attr(parameters, name, true);
      if (v && std::string(name) == param::base_type && *v != base_type_rough &&
          *v != base_type_smooth) {
        problem(label(name), "\"rough\" or \"smooth\"", quoted(*v));
      }
    }
    if (f_.exists(parameters_walls) && group(parameters_walls, false)) {
      for (const auto& name : f_.attribute_names(parameters_walls)) {
        std::size_t used = 0;
        long long wall = 0;
        try {
          wall = std::stoll(name, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != name.size() || wall >= 0) {
          problem(std::string(parameters_walls) + " attr " + name,
                  "attributes named by negative wall ids (\"-1\", \"-2\", ...)", quoted(name));
          continue;
        }
        string_attr(parameters_walls, name.c_str(), true);
      }
    }
  }
};

}  // namespace

std::vector<std::string> SchemaReport::messages() const {
  std::vector<std::string> out;
  out.reserve(problems.size());
  for (const auto& p : problems) out.push_back(io_message(path, p.object, p.expected, p.got));
  return out;
}

std::vector<std::string> SchemaReport::optional_groups() const {
  std::vector<std::string> out;
  if (has_contacts) out.emplace_back(contacts);
  if (has_timeseries) out.emplace_back(timeseries);
  if (has_observables) out.emplace_back(observables);
  if (has_parameters) out.emplace_back(parameters);
  return out;
}

SchemaReport check_dump(const h5::File& file) {
  SchemaReport report;
  report.path = file.path();
  Checker(file, report).run();
  return report;
}

SchemaReport check_dump(const std::string& path) {
  try {
    const h5::File file = h5::File::open(path);
    return check_dump(file);
  } catch (const IoError& e) {
    SchemaReport report;
    report.path = path;
    report.problems.push_back(problem_from_error(path, e.what()));
    return report;
  }
}

void throw_if_invalid(const SchemaReport& report) {
  if (report.ok()) return;
  std::string text = join(report.messages(), "\n");
  if (report.problems.size() > 1) {
    text += "\n(" + std::to_string(report.problems.size()) + " problems)";
  }
  throw IoError(text);
}

SchemaReport require_valid_dump(const std::string& path) {
  SchemaReport report = check_dump(path);
  throw_if_invalid(report);
  return report;
}

}  // namespace jam::schema
