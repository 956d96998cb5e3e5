#include "analysis/formats/case_record.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sim/schema/errors.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::formats {

namespace fs = std::filesystem;
using nlohmann::json;

std::string case_name(const CaseSpec& s) {
  char gap[32];
  const double um = s.gap_height * 1e6;
  if (std::abs(um - std::round(um)) < 0.05) {
    std::snprintf(gap, sizeof gap, "%.0f", um);
  } else {
    std::snprintf(gap, sizeof gap, "%.1f", um);
  }
  std::string name = "gap" + std::string(gap) + "um-" + s.base + "-seed" + std::to_string(s.seed);
  return name;
}

json to_json(const CaseRecord& r) {
  return {{"schema", "jamscope.case/1"},
          {"spec",
           {{"preset", r.spec.preset},
            {"gap_height", r.spec.gap_height},
            {"base", r.spec.base},
            {"seed", r.spec.seed},
            {"sets", r.spec.sets}}},
          {"name", case_name(r.spec)},
          {"state", r.state},
          {"failed", r.failed},
          {"error", r.error ? json(*r.error) : json(nullptr)},
          {"attempts", r.attempts},
          {"simulate_seconds", r.simulate_seconds},
          {"analyse_seconds", r.analyse_seconds},
          {"d90", r.d90}};
}

CaseRecord case_record_from_json(const json& j, const std::string& source) {
  auto need = [&](const json& obj, const char* key) -> const json& {
    if (!obj.is_object() || !obj.contains(key)) throw IoError(source + ": " + key + ": missing");
    return obj[key];
  };
  try {
    CaseRecord r;
    const json& s = need(j, "spec");
    r.spec.preset = need(s, "preset").get<std::string>();
    r.spec.gap_height = need(s, "gap_height").get<double>();
    r.spec.base = need(s, "base").get<std::string>();
    r.spec.seed = need(s, "seed").get<std::int64_t>();
    r.spec.sets = need(s, "sets").get<std::vector<std::string>>();
    r.state = need(j, "state").get<std::string>();
    r.failed = need(j, "failed").get<bool>();
    if (!need(j, "error").is_null()) r.error = j["error"].get<std::string>();
    r.attempts = need(j, "attempts").get<int>();
    r.simulate_seconds = need(j, "simulate_seconds").get<double>();
    r.analyse_seconds = need(j, "analyse_seconds").get<double>();
    r.d90 = need(j, "d90").get<double>();
    return r;
  } catch (const json::exception& e) {
    throw IoError(source + ": expected a case record (jamscope.case/1): " + e.what());
  }
}

std::optional<CaseRecord> read_case_record(const fs::path& dir) {
  const fs::path p = dir / "case.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    throw IoError(p.string() + ": not JSON (" + e.what() + ")");
  }
  return case_record_from_json(j, p.string());
}

void write_case_record(const fs::path& dir, const CaseRecord& r) {
  schema::write_file_atomically(dir / "case.json", to_json(r).dump(2) + "\n");
}

}  // namespace jam::formats
