#pragma once
// Pieces shared by the run and campaign pages: filling the template, embedding JSON safely,
// reading and writing files.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace kosmodyn::report::page {

/// Replaces the one marker `<!--KOSMODYN:NAME-->` of a template (logic_error if not exactly one).
void fill(std::string& page, const std::string& name, std::string_view text);
/// JSON text that cannot end the <script> element holding it ('<' written as \u003c).
std::string json_for_script(const nlohmann::ordered_json& j);
std::string html_escape(std::string_view s);
/// Fills the markers every page has: TITLE, UPLOT_CSS, REPORT_CSS, UPLOT_LICENSE, UPLOT_JS,
/// COMMON_JS.
/// Throws std::runtime_error when this kosmodyn was built without uPlot.
std::string start_page(std::string_view template_html, const std::string& title);
std::string read_text_file(const std::filesystem::path& file);
/// Writes via `file`.tmp and a rename, so a failure never leaves half a page.
void write_text_file(const std::filesystem::path& file, const std::string& text);
/// summary.json parsed; a syntax error becomes an InputError with file, line and column.
nlohmann::ordered_json parse_summary_json(const std::string& text, const std::string& source);

}  // namespace kosmodyn::report::page
