#pragma once
// OUT/pooled.json and OUT/pooled.html of `jamscope pool`, and the same
// sections inside the study report.
#include <filesystem>
#include <string>

#include "analysis/pool/pooled.hpp"
#include "analysis/formats/html.hpp"
#include "analysis/report/measured_layers.hpp"

namespace jam::report {

// The verdicts, the figures (effect per base, lag scan, stability scatter,
// size classes) and the tables (per-case contrasts, size classes, regimes)
// as sections of an existing page.
void add_pool_sections(formats::Html& h, const pool::PooledResult& r);

// The page: the cases, the empty area of each against the gap with the paper's Fig. 3 values
// and the measured layers (interactive; links relative to `out`), and the sections above.
std::string pooled_html(const pool::PooledResult& r, const std::string& title,
                        const std::vector<report::MeasuredLayer>& measured = {},
                        const std::filesystem::path& out = {});

struct PoolFiles {
  std::filesystem::path json, html;
};

// Writes OUT/pooled.html, then OUT/pooled.json, each through a temporary
// and a rename: a failure leaves no new pooled.json. Throws jam::IoError
// naming the file.
PoolFiles write_pool_outputs(const std::filesystem::path& out, const pool::PooledResult& r, const std::string& title,
                             const std::vector<report::MeasuredLayer>& measured = {});

}  // namespace jam::report
