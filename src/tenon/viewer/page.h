#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace tenon::viewer {

// The viewer page: one self-contained HTML file holding its style, three.js, the orbit controls,
// the viewer script and the scene document, so that it opens from disk with no server and makes
// no request. Every asset was embedded into the program when it was built.
std::string page_html(const nlohmann::ordered_json& scene);

// Writes page_html(scene) to `path` atomically.
void write_page(const std::string& path, const nlohmann::ordered_json& scene);

}  // namespace tenon::viewer
