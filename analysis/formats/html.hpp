#pragma once
// A self-contained HTML page: headings, paragraphs, tables and PNG figures
// embedded as base64 data URIs, so a report is one file that can be mailed
// or archived. Text is escaped; numbers are formatted by the caller.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace jam::formats {

std::string escape(const std::string& text);
std::string base64(const std::vector<std::uint8_t>& bytes);

class Html {
 public:
  explicit Html(const std::string& title);
  Html& h1(const std::string& text);
  Html& h2(const std::string& text, const std::string& id = {});
  Html& h3(const std::string& text);
  Html& p(const std::string& text);
  // Raw HTML (already escaped), for links and small inline markup.
  Html& raw(const std::string& html);
  Html& list(const std::vector<std::string>& items);
  // A table; cells are text (escaped). `numeric` right-aligns the columns it marks.
  Html& table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
              const std::vector<bool>& numeric = {});
  Html& figure(const std::vector<std::uint8_t>& png, const std::string& caption);
  // The PNG at `path`, embedded; a note in the page when it is missing.
  Html& figure_file(const std::filesystem::path& path, const std::string& caption);
  std::string str() const;

 private:
  std::string head_, body_;
};

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path);

}  // namespace jam::formats
