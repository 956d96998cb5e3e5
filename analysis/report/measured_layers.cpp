#include "analysis/report/measured_layers.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>

#include "analysis/formats/numeric_csv.hpp"
#include "sim/schema/errors.hpp"

namespace jam::report {

using namespace formats;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::optional<double> number_cell(const std::string& cell, const std::string& where, const std::string& column) {
  if (cell.empty()) return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc{} || end != cell.data() + cell.size() || !std::isfinite(v))
    throw IoError(where + ": column '" + column + "' holds '" + cell + "', expected a finite number");
  return v;
}

double layer_image_empty(const fs::path& folder, const std::string& where) {
  const fs::path p = folder / "summary.json";
  std::ifstream in(p);
  if (!in) throw IoError(where + ": layer_image " + p.string() + ": cannot read (expected a `jamscope layer-image` output)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw IoError(p.string() + ": not JSON (" + e.what() + ")");
  }
  if (!j.contains("layer") || !j["layer"].is_object() || !j["layer"].contains("empty_area_fraction") ||
      !j["layer"]["empty_area_fraction"].is_number())
    throw IoError(p.string() + ": no number layer.empty_area_fraction (expected a `jamscope layer-image` output)");
  return j["layer"]["empty_area_fraction"].get<double>();
}

}  // namespace

std::vector<MeasuredLayer> read_measured_layers(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw IoError(csv.string() + ": cannot read (the measured empty areas)");
  std::string line;
  std::size_t number = 0;
  std::map<std::string, std::size_t> col;
  std::vector<MeasuredLayer> out;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string> cells = csv_cells(line);
    if ((cells.size() == 1 && cells[0].empty()) || (!cells[0].empty() && cells[0][0] == '#')) continue;
    const std::string where = csv.string() + ":" + std::to_string(number);
    if (col.empty()) {
      for (std::size_t k = 0; k < cells.size(); ++k) col[cells[k]] = k;
      auto has = [&](const char* c) { return col.count(c) > 0; };
      if (!has("base")) throw IoError(where + ": the header has no 'base' column (expected base,gap_height,empty_area_fraction[,source])");
      if (!has("gap_height") && !has("gap_over_d90"))
        throw IoError(where + ": the header has neither 'gap_height' [m] nor 'gap_over_d90'");
      if (!has("empty_area_fraction") && !has("layer_image"))
        throw IoError(where + ": the header has neither 'empty_area_fraction' nor 'layer_image'");
      continue;
    }
    if (cells.size() > col.size())
      throw IoError(where + ": " + std::to_string(cells.size()) + " cells, the header names " + std::to_string(col.size()));
    auto cell = [&](const char* c) -> std::string {
      const auto it = col.find(c);
      return it == col.end() || it->second >= cells.size() ? std::string() : cells[it->second];
    };
    MeasuredLayer m;
    m.base = cell("base");
    if (m.base != "rough" && m.base != "smooth")
      throw IoError(where + ": column 'base' holds '" + m.base + "', expected rough or smooth");
    m.gap_height = number_cell(cell("gap_height"), where, "gap_height");
    m.gap_over_d90 = number_cell(cell("gap_over_d90"), where, "gap_over_d90");
    if (!m.gap_height && !m.gap_over_d90) throw IoError(where + ": neither gap_height nor gap_over_d90 is given");
    if ((m.gap_height && *m.gap_height <= 0) || (m.gap_over_d90 && *m.gap_over_d90 <= 0))
      throw IoError(where + ": the gap must be > 0 (gap_height in metres)");
    if (m.gap_height && *m.gap_height > 0.1)
      throw IoError(where + ": gap_height " + cell("gap_height") + " m is more than 10 cm (SI: metres, e.g. 3e-4)");
    const std::optional<double> e = number_cell(cell("empty_area_fraction"), where, "empty_area_fraction");
    const std::string image = cell("layer_image");
    if (e.has_value() == !image.empty())
      throw IoError(where + ": give exactly one of empty_area_fraction and layer_image");
    if (e) {
      if (*e < 0.0 || *e > 1.0)
        throw IoError(where + ": empty_area_fraction " + cell("empty_area_fraction") + " is outside 0..1 (a fraction, not %)");
      m.empty_area_fraction = *e;
    } else {
      const fs::path folder = fs::path(image).is_absolute() ? fs::path(image) : csv.parent_path() / image;
      m.empty_area_fraction = layer_image_empty(folder, where);
    }
    m.source = cell("source");
    if (m.source.empty()) m.source = image.empty() ? csv.filename().string() + ":" + std::to_string(number) : image;
    out.push_back(std::move(m));
  }
  if (col.empty()) throw IoError(csv.string() + ": empty (expected a header: base,gap_height,empty_area_fraction[,source])");
  if (out.empty()) throw IoError(csv.string() + ": a header but no measured layer");
  return out;
}

std::optional<double> shared_heap_d90(const std::vector<double>& d90s) {
  if (d90s.empty() || !(d90s.front() > 0.0)) return std::nullopt;
  for (const double d : d90s)
    if (!(std::abs(d - d90s.front()) <= 1e-9 * d90s.front())) return std::nullopt;
  return d90s.front();
}

std::vector<MeasuredPoint> place_measured(const std::vector<MeasuredLayer>& measured, std::optional<double> d90,
                                          bool in_d90, std::vector<std::string>& unplaced) {
  std::vector<MeasuredPoint> out;
  const bool known = d90 && *d90 > 0.0;
  for (const MeasuredLayer& m : measured) {
    std::optional<double> x;
    if (in_d90) {
      if (m.gap_over_d90) x = *m.gap_over_d90;
      else if (m.gap_height && known) x = *m.gap_height / *d90;
    } else {
      if (m.gap_height) x = *m.gap_height * 1e6;
      else if (m.gap_over_d90 && known) x = *m.gap_over_d90 * *d90 * 1e6;
    }
    if (!x) {
      unplaced.push_back("measured layer " + m.source + " not drawn: its gap cannot be placed on this axis (the cases " +
                         "share no one heap D90); give " + (in_d90 ? "gap_over_d90" : "gap_height") + " in the CSV");
      continue;
    }
    out.push_back({m.base, m.source, *x, m.empty_area_fraction});
  }
  return out;
}

json measured_json(const std::vector<MeasuredLayer>& v) {
  json a = json::array();
  for (const MeasuredLayer& m : v)
    a.push_back({{"base", m.base},
                 {"gap_height", m.gap_height ? json(*m.gap_height) : json(nullptr)},
                 {"gap_over_d90", m.gap_over_d90 ? json(*m.gap_over_d90) : json(nullptr)},
                 {"empty_area_fraction", m.empty_area_fraction},
                 {"source", m.source}});
  return a;
}

std::vector<MeasuredLayer> measured_from_json(const json& a, const std::string& where) {
  std::vector<MeasuredLayer> out;
  if (a.is_null()) return out;
  if (!a.is_array()) throw IoError(where + ": 'measured' is not an array");
  for (const json& j : a) {
    if (!j.is_object() || !j.contains("base") || !j["base"].is_string() || !j.contains("empty_area_fraction") ||
        !j["empty_area_fraction"].is_number())
      throw IoError(where + ": an entry of 'measured' lacks base or empty_area_fraction");
    MeasuredLayer m;
    m.base = j["base"].get<std::string>();
    if (j.contains("gap_height") && j["gap_height"].is_number()) m.gap_height = j["gap_height"].get<double>();
    if (j.contains("gap_over_d90") && j["gap_over_d90"].is_number()) m.gap_over_d90 = j["gap_over_d90"].get<double>();
    if (!m.gap_height && !m.gap_over_d90) throw IoError(where + ": an entry of 'measured' has no gap");
    m.empty_area_fraction = j["empty_area_fraction"].get<double>();
    m.source = j.value("source", std::string());
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace jam::report
