#include "kosmodyn/report/page.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/report/assets.hpp"
#include "kosmodyn/report/timeseries.hpp"
#include "kosmodyn/sim/atomic_file.hpp"

namespace kosmodyn::report::page {

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the one marker `<!--KOSMODYN:NAME-->` of the template.
void fill(std::string& page, const std::string& name, std::string_view text) {
  const std::string marker = "<!--KOSMODYN:" + name + "-->";
  const auto pos = page.find(marker);
  if (pos == std::string::npos || page.find(marker, pos + 1) != std::string::npos)
    throw std::logic_error("report template: marker " + marker + " must appear exactly once");
  page.replace(pos, marker.size(), text);
}

// Text placed inside <script> must not close it: "</script" in a string would end the element.
// In JSON, '<' only occurs inside strings, where \u003c means the same character.
std::string json_for_script(const nlohmann::ordered_json& j) {
  const std::string dumped = j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  std::string out;
  out.reserve(dumped.size());
  for (const char c : dumped) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

std::string html_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

nlohmann::ordered_json parse_summary_json(const std::string& text, const std::string& source) {
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::ordered_json::parse_error& e) {
    // nlohmann reports a byte offset; people look for a line and a column.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     ": not valid JSON (" + e.what() + ")");
  }
}

std::string start_page(std::string_view template_html, const std::string& title) {
  if (assets::uplot_js().empty())
    throw std::runtime_error(
        "this kosmodyn was built without the plotting library (report/node_modules was missing at "
        "build time); run scripts/install-deps.sh (it runs npm ci in report/), then rebuild");
  std::string page(template_html);
  fill(page, "TITLE", html_escape(title));
  fill(page, "UPLOT_CSS", assets::uplot_css());
  fill(page, "REPORT_CSS", assets::report_css());
  fill(page, "UPLOT_LICENSE", html_escape("uPlot " + std::string(assets::uplot_version()) + "\n" +
                                          std::string(assets::uplot_license())));
  fill(page, "UPLOT_JS", assets::uplot_js());
  fill(page, "COMMON_JS", assets::common_js());
  return page;
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  // Through "<file>.tmp" and rename; the temporary file is removed when writing fails.
  try {
    sim::write_file_atomically(file, text);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string(e.what()) + " (is the folder writable?)");
  }
}

}  // namespace kosmodyn::report::page
