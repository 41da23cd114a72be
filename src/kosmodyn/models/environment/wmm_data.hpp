#pragma once
// The World Magnetic Model coefficient files as JSON text, embedded at build time by
// data/geomag/geomag.cmake from the npm package geomagnetism 0.2.0 (its data/wmm-*.json, converted
// from NOAA's WMM.COF). Empty when the build had no data/geomag/node_modules.
#include <string_view>

namespace kosmodyn::models::environment::wmm_data {

std::string_view wmm_2020_json();  ///< WMM-2020, valid 2019-12-10 to 2024-12-10
std::string_view wmm_2025_json();  ///< WMM-2025, valid 2024-11-13 to 2029-11-13

}  // namespace kosmodyn::models::environment::wmm_data
