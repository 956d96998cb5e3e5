#include "analysis/formats/vega_bundle.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "analysis/formats/html.hpp"
#include "sim/schema/errors.hpp"

namespace jam::formats {

namespace fs = std::filesystem;

namespace {

// What vega-parser and vega-view need, each after the modules it requires (their UMD
// headers' require() lists). Projections, geo, force, hierarchy, label, regression,
// voronoi, word clouds and crossfilter are left out: no jamscope figure uses them.
constexpr const char* modules[] = {
    "vega-util",       "vega-canvas",    "vega-time",      "vega-format",     "vega-loader",
    "vega-dataflow",   "vega-statistics", "vega-scale",    "vega-scenegraph", "vega-expression",
    "vega-selection",  "vega-event-selector", "vega-functions", "vega-parser", "vega-runtime",
    "vega-view",       "vega-transforms", "vega-view-transforms", "vega-encode"};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in.good() && !in.eof()) throw IoError(p.string() + ": cannot read (a Vega module of libjs-vega)");
  std::string text = s.str();
  // The source-map comment would make a browser's developer tools look for a file the
  // report does not carry.
  if (const auto at = text.rfind("//# sourceMappingURL="); at != std::string::npos) text.erase(at);
  return text;
}

}  // namespace

fs::path vega_dir() {
  if (const char* d = std::getenv("JAMSCOPE_VEGA_DIR"); d && *d) return d;
  return "/usr/share/javascript/vega";
}

VegaBundle vega_bundle() {
  const fs::path dir = vega_dir();
  VegaBundle b;
  std::size_t absent = 0;
  for (const char* m : modules) {
    const fs::path p = dir / (std::string(m) + ".min.js");
    if (fs::is_regular_file(p)) continue;
    if (absent++ == 0) b.missing = p.string();
  }
  if (absent > 0) {
    b.missing += (absent > 1 ? " and " + std::to_string(absent - 1) + " more of Vega's modules" : std::string()) +
                 " not found (install Debian's libjs-vega, or point JAMSCOPE_VEGA_DIR at its modules)";
    return b;
  }
  std::string s =
      "/* Vega 5 (https://vega.github.io), Copyright (c) 2015-2021, University of Washington\n"
      "   Interactive Data Lab, BSD-3-Clause; the modules of Debian's libjs-vega, wrapped by jamscope. */\n"
      "var vega = (function () {\n"
      "  var mods = {};\n"
      "  function req(name) {\n"
      "    var m = mods[name === 'vega-selections' ? 'vega-selection' : name];\n"
      "    if (!m) throw new Error('jamscope report: Vega module ' + name + ' is not inlined');\n"
      "    return m;\n"
      "  }\n"
      "  function def(name, body) {\n"
      "    var module = {exports: {}};\n"
      "    body.call(module.exports, module.exports, module, req);\n"
      "    mods[name] = module.exports;\n"
      "  }\n";
  for (const char* m : modules) {
    s += "  def('" + std::string(m) + "', function (exports, module, require) {\n";
    s += read_text(dir / (std::string(m) + ".min.js"));
    s += "\n  });\n";
  }
  s += "  mods['vega-util'].extend(mods['vega-dataflow'].transforms, mods['vega-transforms'],\n"
       "      mods['vega-view-transforms'], mods['vega-encode']);\n"
       "  return {parse: mods['vega-parser'].parse, View: mods['vega-view'].View};\n"
       "})();\n";
  b.script = std::move(s);
  return b;
}

std::string script_safe(std::string t) {
  for (std::size_t at = 0; (at = t.find("</", at)) != std::string::npos; at += 3) t.replace(at, 2, "<\\/");
  return t;
}

std::string vega_figure_html(const std::string& id, const nlohmann::json& spec) {
  return "<div class=\"vega-figure\" id=\"" + escape(id) + "\"></div>\n<script>\n(function () {\n  var spec = " +
         script_safe(spec.dump()) +
         ";\n  var view = new vega.View(vega.parse(spec), {renderer: 'svg', container: '#" + id +
         "', hover: true});\n  window.jamscopeViews = window.jamscopeViews || {};\n  window.jamscopeViews['" + id +
         "'] = view;\n  view.runAsync();\n})();\n</script>\n";
}

std::string vega_page_figure(const std::string& id, const nlohmann::json& spec) {
  const VegaBundle vega = vega_bundle();
  if (vega.script.empty()) return "<p>" + escape("No interactive figure: " + vega.missing + ".") + "</p>\n";
  return "<script>\n" + vega.script + "</script>\n" + vega_figure_html(id, spec);
}

}  // namespace jam::formats
