# The report face (src/kosmodyn/report/): embeds the page template, its script and style, and
# uPlot (pinned in report/package-lock.json, installed by scripts/install-deps.sh with npm ci)
# into a generated source of kosmodyn_core, and registers the browser test.
# Included once from the top-level CMakeLists.txt, after kosmodyn_core and the tests exist.
# No network at build time: without report/node_modules, kosmodyn builds and `kosmodyn report`
# says what to install.
set(KOSMODYN_REPORT_DIR ${CMAKE_CURRENT_LIST_DIR})
set(_uplot ${KOSMODYN_REPORT_DIR}/node_modules/uplot)
set(_assets
  template_html=${KOSMODYN_REPORT_DIR}/src/report.html
  report_js=${KOSMODYN_REPORT_DIR}/src/report.js
  report_css=${KOSMODYN_REPORT_DIR}/src/report.css
  campaign_html=${KOSMODYN_REPORT_DIR}/src/campaign.html
  campaign_js=${KOSMODYN_REPORT_DIR}/src/campaign.js
  common_js=${KOSMODYN_REPORT_DIR}/src/common.js)
set(_deps ${KOSMODYN_REPORT_DIR}/src/report.html ${KOSMODYN_REPORT_DIR}/src/report.js
  ${KOSMODYN_REPORT_DIR}/src/report.css ${KOSMODYN_REPORT_DIR}/src/campaign.html
  ${KOSMODYN_REPORT_DIR}/src/campaign.js ${KOSMODYN_REPORT_DIR}/src/common.js
  ${KOSMODYN_REPORT_DIR}/embed_assets.cmake)
set(_uplot_version "")
if(EXISTS ${_uplot}/dist/uPlot.iife.min.js AND EXISTS ${_uplot}/package.json)
  file(READ ${_uplot}/package.json _uplot_package)
  string(JSON _uplot_version GET "${_uplot_package}" version)
  list(APPEND _assets uplot_js=${_uplot}/dist/uPlot.iife.min.js uplot_css=${_uplot}/dist/uPlot.min.css
    uplot_license=${_uplot}/LICENSE)
  list(APPEND _deps ${_uplot}/dist/uPlot.iife.min.js ${_uplot}/dist/uPlot.min.css ${_uplot}/LICENSE
    ${_uplot}/package.json)
  message(STATUS "kosmodyn report: embedding uPlot ${_uplot_version}")
else()
  list(APPEND _assets uplot_js= uplot_css= uplot_license=)
  message(WARNING "kosmodyn report: report/node_modules is missing, so `kosmodyn report` will refuse "
    "to write report.html. Run scripts/install-deps.sh (npm ci in report/) and configure again.")
endif()
string(REPLACE ";" "|" _assets "${_assets}")
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated/kosmodyn/report/assets.cpp)
add_custom_command(OUTPUT ${_generated}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_generated} -DASSETS=${_assets} -DUPLOT_VERSION=${_uplot_version}
          -P ${KOSMODYN_REPORT_DIR}/embed_assets.cmake
  DEPENDS ${_deps}
  COMMENT "Embedding the report page and uPlot into kosmodyn"
  VERBATIM)
target_sources(kosmodyn_core PRIVATE ${_generated})
# A fresh `npm ci` rewrites this file, so the next build configures again and embeds uPlot.
if(EXISTS ${KOSMODYN_REPORT_DIR}/node_modules/.package-lock.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${KOSMODYN_REPORT_DIR}/node_modules/.package-lock.json)
endif()

# Browser test: tests/report/browser_test.mjs opens a generated report in Debian's Chromium via
# playwright-core. It exits 77 (ctest: skipped) when Chromium or report/node_modules is missing.
if(KOSMODYN_BUILD_TESTS)
  find_program(KOSMODYN_NODE NAMES node nodejs)
  if(KOSMODYN_NODE)
    add_test(NAME report.browser
      COMMAND ${KOSMODYN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/report/browser_test.mjs
              --kosmodyn $<TARGET_FILE:kosmodyn> --out ${CMAKE_CURRENT_BINARY_DIR}/tests/report/browser)
    set_tests_properties(report.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS report)
  else()
    message(STATUS "kosmodyn report: node not found, the browser test is not registered")
  endif()
endif()
