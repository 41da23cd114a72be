#pragma once
// Text compiled into the kosmodyn binary so that report.html opens offline: the page templates,
// their scripts and style (report/src/), and the plotting library uPlot (from report/node_modules,
// pinned by report/package-lock.json). The definitions are generated at build time by
// report/embed_assets.cmake into <build>/generated/kosmodyn/report/assets.cpp.
#include <string_view>

namespace kosmodyn::report::assets {

std::string_view template_html();
std::string_view report_js();
std::string_view report_css();
std::string_view campaign_html();
std::string_view campaign_js();
std::string_view common_js();  ///< shared by both pages
std::string_view uplot_js();       ///< empty when the build found no report/node_modules
std::string_view uplot_css();
std::string_view uplot_license();
std::string_view uplot_version();  ///< from uPlot's package.json, e.g. "1.6.32"

}  // namespace kosmodyn::report::assets
