#include "analysis/report/reference_study.hpp"

#include <cmath>
#include <fstream>

#include "sim/schema/errors.hpp"

namespace jam::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::optional<double> number_or_none(const json& g, const char* key) {
  if (g.contains(key) && g[key].is_number()) return g[key].get<double>();
  return std::nullopt;
}

ReferenceGroup group_from_json(const json& g, const std::string& where) {
  const auto need = [&](const char* key, bool number) {
    if (!g.is_object() || !g.contains(key) || (number ? !g[key].is_number() : !g[key].is_string()))
      throw IoError(where + ": a group lacks '" + key + "' (expected " + (number ? "a number" : "a string") + ")");
  };
  need("base", false);
  need("gap_height", true);
  if (!g.contains("cases") || !g["cases"].is_number_unsigned())
    throw IoError(where + ": a group lacks 'cases' (expected a whole number >= 0)");
  ReferenceGroup r;
  r.base = g["base"].get<std::string>();
  r.gap_height = g["gap_height"].get<double>();
  r.cases = g["cases"].get<std::size_t>();
  if (!(std::isfinite(r.gap_height) && r.gap_height > 0.0))
    throw IoError(where + ": a group's 'gap_height' is not a length > 0 [m]");
  // Null or absent: unknown; a number must lie in its range (a fraction of 65 for 0.65 would
  // draw at 6500 %).
  const auto checked = [&](const char* key, bool ok(double), const char* expected) {
    const auto v = number_or_none(g, key);
    if (v && !ok(*v)) throw IoError(where + ": a group's '" + key + "' is " + std::to_string(*v) + ", expected " + expected);
    return v;
  };
  r.gap_over_d90 = checked("gap_over_d90", [](double v) { return std::isfinite(v) && v > 0.0; }, "a ratio > 0");
  // A group none of whose seeds was analysed has no empty area; it is kept, and not drawn.
  const auto e = checked("empty_area_fraction_mean", [](double v) { return v >= 0.0 && v <= 1.0; }, "a fraction in [0, 1]");
  if (r.cases > 0 && !e) throw IoError(where + ": a group with analysed cases lacks 'empty_area_fraction_mean'");
  r.empty_mean = e.value_or(std::nan(""));
  r.empty_sd = checked("empty_area_fraction_sd", [](double v) { return v >= 0.0 && v <= 1.0; }, "a fraction in [0, 1]");
  r.phi_mean = checked("phi_mean", [](double v) { return std::isfinite(v) && v >= 0.0; }, "a length >= 0 [m]");
  return r;
}

}  // namespace

ReferenceStudy read_reference_study(const fs::path& study_dir) {
  const fs::path p = study_dir / "study.json";
  std::ifstream in(p);
  if (!in) throw IoError(p.string() + ": no such file (expected the folder of a 'jamscope study')");
  const json j = json::parse(in, nullptr, false);
  if (!j.is_object()) throw IoError(p.string() + ": not JSON");
  if (!j.contains("groups") || !j["groups"].is_array())
    throw IoError(p.string() + ": no 'groups' array (written by jamscope study and jamscope report since 2026-12)");
  ReferenceStudy r;
  r.label = j.contains("title") && j["title"].is_string() ? j["title"].get<std::string>() : study_dir.string();
  r.source = study_dir.string();
  for (const json& g : j["groups"]) r.groups.push_back(group_from_json(g, p.string()));
  return r;
}

json reference_json(const std::optional<ReferenceStudy>& r) {
  if (!r) return nullptr;
  json groups = json::array();
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  for (const ReferenceGroup& g : r->groups)
    groups.push_back({{"base", g.base},
                      {"gap_height", g.gap_height},
                      {"gap_over_d90", opt(g.gap_over_d90)},
                      {"cases", g.cases},
                      {"empty_area_fraction_mean", std::isfinite(g.empty_mean) ? json(g.empty_mean) : json(nullptr)},
                      {"empty_area_fraction_sd", opt(g.empty_sd)},
                      {"phi_mean", opt(g.phi_mean)}});
  return {{"label", r->label}, {"source", r->source}, {"groups", groups}};
}

std::optional<ReferenceStudy> reference_from_json(const json& j, const std::string& where) {
  if (j.is_null()) return std::nullopt;
  if (!j.is_object() || !j.contains("groups") || !j["groups"].is_array())
    throw IoError(where + ": 'reference' is not an object with a 'groups' array");
  for (const char* key : {"label", "source"})
    if (j.contains(key) && !j[key].is_string()) throw IoError(where + ": 'reference' '" + key + "' is not a string");
  ReferenceStudy r;
  r.label = j.value("label", std::string("reference study"));
  r.source = j.value("source", std::string());
  for (const json& g : j["groups"]) r.groups.push_back(group_from_json(g, where + " 'reference'"));
  return r;
}

const ReferenceGroup* reference_group_at(const ReferenceStudy& r, const std::string& base, double gap_height,
                                         std::optional<double> gap_over_d90) {
  for (const ReferenceGroup& g : r.groups) {
    if (g.base != base) continue;
    const bool same = gap_over_d90 && g.gap_over_d90 ? std::abs(*gap_over_d90 - *g.gap_over_d90) < 0.02
                                                     : std::abs(gap_height - g.gap_height) < 0.5e-6;
    if (same) return &g;
  }
  return nullptr;
}

}  // namespace jam::report
