#include "analysis/formats/html.hpp"

#include <boost/archive/iterators/base64_from_binary.hpp>
#include <boost/archive/iterators/transform_width.hpp>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "sim/schema/errors.hpp"
#include "sim/schema/markup.hpp"

namespace jam::formats {

namespace fs = std::filesystem;

std::string escape(const std::string& text) { return schema::markup_escape(text); }

std::string base64(const std::vector<std::uint8_t>& bytes) {
  using namespace boost::archive::iterators;
  using It = base64_from_binary<transform_width<std::vector<std::uint8_t>::const_iterator, 6, 8>>;
  std::string out(It(bytes.begin()), It(bytes.end()));
  out.append((3 - bytes.size() % 3) % 3, '=');
  return out;
}

Html::Html(const std::string& title) {
  head_ = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + escape(title) +
          "</title>\n<style>\n"
          "body{font-family:system-ui,sans-serif;max-width:1300px;margin:2em auto;padding:0 1em;color:#222}\n"
          "table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.9em}\n"
          "th,td{border:1px solid #ccc;padding:0.25em 0.6em}th{background:#f0f0f0}\n"
          "td.n{text-align:right;font-variant-numeric:tabular-nums}\n"
          "figure{margin:1em 0 2em}figure img{max-width:100%;border:1px solid #ddd}\n"
          "figcaption{font-size:0.9em;color:#555}\n"
          "</style></head><body>\n";
}

Html& Html::h1(const std::string& text) {
  body_ += "<h1>" + escape(text) + "</h1>\n";
  return *this;
}
Html& Html::h2(const std::string& text, const std::string& id) {
  body_ += (id.empty() ? "<h2>" : "<h2 id=\"" + escape(id) + "\">") + escape(text) + "</h2>\n";
  return *this;
}
Html& Html::h3(const std::string& text) {
  body_ += "<h3>" + escape(text) + "</h3>\n";
  return *this;
}
Html& Html::p(const std::string& text) {
  body_ += "<p>" + escape(text) + "</p>\n";
  return *this;
}
Html& Html::raw(const std::string& html) {
  body_ += html + "\n";
  return *this;
}
Html& Html::list(const std::vector<std::string>& items) {
  body_ += "<ul>\n";
  for (const auto& i : items) body_ += "<li>" + escape(i) + "</li>\n";
  body_ += "</ul>\n";
  return *this;
}

Html& Html::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                  const std::vector<bool>& numeric) {
  body_ += "<table><tr>";
  for (const auto& h : header) body_ += "<th>" + escape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const bool n = c < numeric.size() && numeric[c];
      body_ += (n ? "<td class=\"n\">" : "<td>") + escape(row[c]) + "</td>";
    }
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
  return *this;
}

Html& Html::figure(const std::vector<std::uint8_t>& png, const std::string& caption) {
  body_ += "<figure><img alt=\"" + escape(caption) + "\" src=\"data:image/png;base64," + base64(png) +
           "\"><figcaption>" + escape(caption) + "</figcaption></figure>\n";
  return *this;
}

Html& Html::figure_file(const fs::path& path, const std::string& caption) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    body_ += "<p><em>" + escape(caption) + ": not made (" + escape(path.filename().string()) +
             " is missing; the analysis notes say why)</em></p>\n";
    return *this;
  }
  return figure(read_bytes(path), caption);
}

std::string Html::str() const { return head_ + body_ + "</body></html>\n"; }

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace jam::formats
