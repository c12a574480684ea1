#pragma once

#include <string>

namespace tenon::viewer {

// The page's files as they were when the program was built: src/tenon/viewer/web/ and three.js
// with its orbit controls from Debian's libjs-three (the CMake step embed_web.cmake writes them).
struct WebAssets {
  std::string page_template;   // page.html, with {{tenon:...}} placeholders
  std::string style;           // viewer.css
  std::string viewer_script;   // viewer.js
  std::string three;           // three.min.js
  std::string orbit_controls;  // OrbitControls.js
};

const WebAssets& web_assets();

}  // namespace tenon::viewer
