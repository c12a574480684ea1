#pragma once

#include <optional>
#include <string>

namespace tenon::viewer {

// Still pictures of the viewer page, taken by a headless Chromium.

// The browser to use: $TENON_CHROMIUM when set, else the first of chromium, chromium-browser,
// google-chrome and google-chrome-stable found on PATH. None when there is no browser.
std::optional<std::string> find_chromium();

struct Screenshot {
  std::string page;      // the page file
  std::string fragment;  // what the page shows, without '#' (docs/viewer.md, "URL fragment")
  int width = 1280;      // pixels
  int height = 800;
  std::string png;  // where the picture goes
};

// Loads the page in headless Chromium and writes the picture. Throws Error, with the end of the
// browser's own output, when the browser fails or writes no picture.
void take_screenshot(const std::string& chromium, const Screenshot& shot);

// Every byte of `text` outside [A-Za-z0-9._~-] (and '/' when `keep_slashes`) percent-encoded.
std::string percent_encoded(const std::string& text, bool keep_slashes = false);
// "file:///abs/path", percent-encoded.
std::string file_url(const std::string& path);

}  // namespace tenon::viewer
