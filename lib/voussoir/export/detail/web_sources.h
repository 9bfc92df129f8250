// JavaScript the HTML report inlines, embedded at build time (lib/voussoir/CMakeLists.txt):
// three.js and its OrbitControls from web/node_modules (npm, scripts/setup), and the report's
// own viewer (export/report_viewer.js).
#pragma once

#include <string>

namespace voussoir::detail {

/// three.js's build/three.module.min.js; empty when web/node_modules was absent at build time.
std::string three_module_source();
/// three.js's examples/jsm/controls/OrbitControls.js; empty when absent at build time.
std::string three_orbit_controls_source();
/// The npm version of the embedded three.js ("" when absent).
std::string three_version();
/// export/report_viewer.js.
std::string report_viewer_source();

}  // namespace voussoir::detail
