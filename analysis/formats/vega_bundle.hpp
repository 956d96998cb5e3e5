#pragma once
// Vega (Debian's libjs-vega, BSD-3-Clause) inlined into a report, so the page draws its
// interactive figures offline, from one file. Debian ships Vega as its separate UMD
// modules, not as the upstream single bundle, and in a browser those modules each replace
// the `vega` global instead of extending it. So the page gets the modules it needs, each
// wrapped as a CommonJS module with a small `require` over the ones before it, and a
// `vega` object with the upstream bundle's `parse` and `View`, its transforms registered.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace jam::formats {

// Where the modules are read from: $JAMSCOPE_VEGA_DIR when set, else Debian's
// /usr/share/javascript/vega.
std::filesystem::path vega_dir();

struct VegaBundle {
  std::string script;  // JavaScript defining the global `vega` (empty when unavailable)
  std::string missing; // why it is unavailable: the files not found, for the page's note
};

// Reads the modules once per call; never throws for a missing library (the report then
// keeps its static figures and says why), throws jam::IoError for a file that exists
// but cannot be read.
VegaBundle vega_bundle();

// JSON text made safe inside a <script> element ("</" becomes "<\/", still valid JSON).
std::string script_safe(std::string json_text);

// A <div> and the <script> that draws `spec` into it with the SVG renderer; the view is
// kept as window.jamscopeViews[id] for tests and the browser console. The bundle must be
// on the page before it.
std::string vega_figure_html(const std::string& id, const nlohmann::json& spec);

// For a page with one interactive figure: the bundle and the figure, or, without
// libjs-vega, a paragraph saying what is missing (the page's static figures stay).
std::string vega_page_figure(const std::string& id, const nlohmann::json& spec);

}  // namespace jam::formats
