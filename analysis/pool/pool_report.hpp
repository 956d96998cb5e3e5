#pragma once
// OUT/pooled.json and OUT/pooled.html of `jamscope pool`, and the same
// sections inside the study report.
#include <filesystem>
#include <string>

#include "analysis/pool/pooled.hpp"
#include "analysis/report/html.hpp"

namespace jam::pool {

// The verdicts, the figures (effect per base, lag scan, stability scatter,
// size classes) and the tables (per-case contrasts, size classes, regimes)
// as sections of an existing page.
void add_pool_sections(report::Html& h, const PooledResult& r);

std::string pooled_html(const PooledResult& r, const std::string& title);

struct PoolFiles {
  std::filesystem::path json, html;
};

// Writes OUT/pooled.html, then OUT/pooled.json, each through a temporary
// and a rename: a failure leaves no new pooled.json. Throws jam::IoError
// naming the file.
PoolFiles write_pool_outputs(const std::filesystem::path& out, const PooledResult& r, const std::string& title);

}  // namespace jam::pool
