#include "analysis/report/case_report.hpp"

#include <fstream>
#include <sstream>

#include "analysis/report/case_explorer.hpp"
#include "analysis/formats/html.hpp"
#include "analysis/formats/vega_bundle.hpp"
#include "sim/schema/errors.hpp"
#include "sim/schema/number_text.hpp"
#include "sim/schema/atomic_file.hpp"

namespace jam::report {

using namespace formats;
using schema::fixed;
using schema::fixed_or_dash;

namespace fs = std::filesystem;
using nlohmann::json;


std::string number_or_dash(const json& v, double scale, int decimals) {
  return v.is_number() ? fixed(v.get<double>() * scale, decimals) : "-";
}

json read_summary(const fs::path& case_dir) {
  const fs::path p = case_dir / "analysis" / "summary.json";
  std::ifstream in(p);
  if (!in) throw IoError(p.string() + ": cannot read (the case has no analysis yet)");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::exception& e) {
    throw IoError(p.string() + ": not JSON (" + e.what() + ")");
  }
}

namespace {

const json& at(const json& j, const char* a, const char* b) {
  static const json null = nullptr;
  if (!j.contains(a) || !j[a].is_object() || !j[a].contains(b)) return null;
  return j[a][b];
}

// The interactive figure, or a note saying why the page has none: the static figures
// below stay either way.
void explore_section(Html& h, const fs::path& dir, const json& s) {
  json spec;
  try {
    spec = case_explorer_spec(dir, s);
  } catch (const Error& e) {
    h.p(std::string("No interactive figure: ") + e.what());
    return;
  }
  h.p("The signal the jams were found on, with each jam's window (orange: short, pink: long) and peak. Wheel to "
      "zoom in time, drag to pan, double-click for the whole signal. Hover or click a jam for its numbers; below, "
      "the layer seen from above, a mark at each jam's x_layer (the blade's rear face at its peak), and the chosen "
      "jam's footprint. The marks on the layer choose their jams too.");
  h.raw(vega_page_figure("jamscope-explore", spec));
}

}  // namespace

std::vector<std::pair<std::string, std::string>> headline(const CaseRecord& r, const json& s) {
  auto l = [&](const char* k) -> const json& { return at(s, "layer", k); };
  const double gap = r.spec.gap_height;
  std::vector<std::pair<std::string, std::string>> h = {
      {"preset", r.spec.preset},
      {"gap height", fixed(gap * 1e6, 1) + " µm" + (r.d90 > 0 ? " (" + fixed(gap / r.d90, 2) + " D90)" : "")},
      {"base", r.spec.base},
      {"seed", std::to_string(r.spec.seed)},
      {"particles on the layer", l("particle_count").is_number() ? std::to_string(l("particle_count").get<long>()) : "-"},
      {"empty area (image)", number_or_dash(l("empty_area_fraction"), 100.0, 1) + " %"},
      {"empty area (exact)", number_or_dash(l("empty_area_fraction_exact"), 100.0, 2) + " %"},
      {"empty patches", l("patch_count").is_number() ? std::to_string(l("patch_count").get<long>()) : "-"},
      {"phi = V_p/(L W)", number_or_dash(l("phi"), 1e6, 1) + " µm"},
      {"layer D50 / D90 / d_max", number_or_dash(l("d50"), 1e6, 0) + " / " + number_or_dash(l("d90"), 1e6, 0) +
                                      " / " + number_or_dash(l("d_max"), 1e6, 0) + " µm"},
      {"heap D50 / D90", number_or_dash(l("heap_d50"), 1e6, 0) + " / " + number_or_dash(l("heap_d90"), 1e6, 0) + " µm"},
      {"jams (short / long)", (at(s, "jamming", "short_count").is_number() ? std::to_string(at(s, "jamming", "short_count").get<long>()) : "-") +
                                  " / " +
                                  (at(s, "jamming", "long_count").is_number() ? std::to_string(at(s, "jamming", "long_count").get<long>()) : "-")},
      {"layer after jams vs elsewhere",
       at(s, "correlation", "p_value").is_number()
           ? number_or_dash(at(s, "correlation", "empty_fraction_after_jams"), 100.0, 1) + " % vs " +
                 number_or_dash(at(s, "correlation", "empty_fraction_elsewhere"), 100.0, 1) + " % empty, p = " +
                 fixed(at(s, "correlation", "p_value").get<double>(), 3)
           : "-"},
      {"simulation wall time", fixed(r.simulate_seconds, 1) + " s"},
      {"analysis wall time", fixed(r.analyse_seconds, 2) + " s"},
  };
  return h;
}

std::string case_report_html(const fs::path& dir) {
  const std::optional<CaseRecord> rec = read_case_record(dir);
  if (!rec) throw IoError((dir / "case.json").string() + ": missing (not a case folder)");
  const json s = read_summary(dir);
  const std::string name = case_name(rec->spec);
  Html h("jamscope case " + name);
  h.h1("jamscope case " + name);
  h.p("Preset " + rec->spec.preset + ", gap " + fixed(rec->spec.gap_height * 1e6, 1) + " µm, " + rec->spec.base +
      " base, seed " + std::to_string(rec->spec.seed) +
      (rec->spec.sets.empty() ? "" : "; overrides: " + [&] {
        std::string t;
        for (const auto& x : rec->spec.sets) t += (t.empty() ? "" : ", ") + x;
        return t;
      }()));
  std::vector<std::vector<std::string>> rows;
  for (const auto& [k, v] : headline(*rec, s)) rows.push_back({k, v});
  h.table({"quantity", "value"}, rows, {false, true});

  const fs::path a = dir / "analysis";
  h.h2("Explore: the force signal, its jams and the layer", "explore");
  explore_section(h, dir, s);
  h.h2("Spread layer (paper Fig. 2)");
  h.figure_file(a / "layer.png", "Top view of the layer coloured by particle diameter");
  h.figure_file(a / "patches.png", "Empty patches and the empty fraction along the spreading direction");
  h.h2("Force signal and jams (paper Fig. 6)");
  h.figure_file(a / "signal.png", "Base force with its baseline and the classified jams");
  h.h2("Jammed clusters (paper Fig. 7)");
  h.figure_file(a / "clusters.png", "Chains between blade edge and base, seen from the side");
  h.h2("Force over the layer (paper Fig. 8)");
  h.figure_file(a / "layer_strip.png", "The force against x = U t - th, over the layer, jams boxed");

  h.h2("Events");
  std::vector<std::vector<std::string>> ev;
  const json& events = at(s, "jamming", "events");
  if (events.is_array()) {
    std::size_t i = 0;
    for (const json& e : events) {
      std::string ratios;
      std::size_t n = 0;
      bool persistent = false;
      if (e["clusters"].is_array()) {
        n = e["clusters"].size();
        for (const json& c : e["clusters"]) {
          persistent = persistent || c.value("persistent", false);
          if (ratios.size() < 40) ratios += (ratios.empty() ? "" : ", ") + fixed(c["size_ratio"].get<double>(), 2);
        }
      }
      ev.push_back({std::to_string(i++), e["class"].get<std::string>(), fixed(e["t_peak"].get<double>(), 4),
                    fixed(e["duration"].get<double>() * 1e3, 2), fixed(e["peak_force"].get<double>() * 1e3, 2),
                    number_or_dash(e["x_layer"], 1e3, 3), e["clusters"].is_array() ? std::to_string(n) : "-",
                    ratios.empty() ? "-" : ratios, persistent ? "yes" : "no",
                    e.value("before_constant_speed", false) ? "no (lift or acceleration)" : "yes"});
    }
  }
  const json& jm = s.contains("jamming") ? s["jamming"] : json();
  if (jm.is_object() && jm.contains("events_before_constant_speed") && jm["events_before_constant_speed"].is_number())
    h.p(std::to_string(jm["events_before_constant_speed"].get<long>()) +
        " events started before the blade reached constant speed" +
        (jm["constant_speed_time"].is_number() ? " (at " + fixed(jm["constant_speed_time"].get<double>() * 1e3, 1) + " ms)"
                                               : std::string()) +
        ": they are the start of the motion, not jams at the gap, and get no window on the layer.");
  h.table({"event", "class", "t_peak [s]", "duration [ms]", "peak [mN]", "x_layer [mm]", "chains",
           "size ratios d_max/d_min", "persistent", "at constant speed"},
          ev, {true, false, true, true, true, true, true, false, false, false});

  h.h2("Sizes: layer against heap (paper Figs. 4 and 5)");
  std::vector<std::vector<std::string>> sz;
  const json& classes = at(s, "layer", "size_classes");
  if (classes.is_array()) {
    for (const json& c : classes) {
      sz.push_back({fixed(c["diameter"].get<double>() * 1e6, 1), std::to_string(c["heap_count"].get<long>()),
                    std::to_string(c["layer_count"].get<long>()), number_or_dash(c["heap_fraction"], 100.0, 1),
                    number_or_dash(c["layer_fraction"], 100.0, 1)});
    }
  }
  h.table({"diameter [µm]", "heap", "layer", "heap [%]", "layer [%]"}, sz, {true, true, true, true, true});

  h.h2("Notes");
  std::vector<std::string> notes;
  if (s.contains("notes"))
    for (const json& n : s["notes"]) notes.push_back(n.get<std::string>());
  h.list(notes);
  h.raw("<p>Files: <a href=\"analysis/summary.json\">summary.json</a>, <a href=\"analysis/events.csv\">events.csv</a>, "
        "<a href=\"analysis/clusters.csv\">clusters.csv</a>, <a href=\"analysis/patches.csv\">patches.csv</a>, "
        "<a href=\"analysis/layer_profile.csv\">layer_profile.csv</a>, <a href=\"analysis/size_classes.csv\">"
        "size_classes.csv</a>, the dump <a href=\"run.h5\">run.h5</a> (open <a href=\"run.xdmf\">run.xdmf</a> in "
        "ParaView, <a href=\"run.xdmf2\">run.xdmf2</a> in its legacy XDMF Reader or VisIt).</p>");
  return h.str();
}

fs::path write_case_report(const fs::path& dir) {
  const fs::path p = dir / "report.html";
  schema::write_file_atomically(p, case_report_html(dir));
  return p;
}

}  // namespace jam::report
