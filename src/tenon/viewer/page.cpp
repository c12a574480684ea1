#include "tenon/viewer/page.h"

#include <string_view>

#include "tenon/core/error.h"
#include "tenon/plan/files.h"
#include "tenon/viewer/web_assets.h"

namespace tenon::viewer {
namespace {

// Replaces the one occurrence of `placeholder`; a template without it is a build defect.
void fill(std::string& page, std::string_view placeholder, std::string_view text) {
  const auto at = page.find(placeholder);
  if (at == std::string::npos || page.find(placeholder, at + 1) != std::string::npos) {
    throw Error("viewer page template: expected exactly one " + std::string(placeholder));
  }
  page.replace(at, placeholder.size(), text);
}

// A script inlined into the page must not end its <script> element early.
std::string_view inline_script(std::string_view name, std::string_view script) {
  if (script.find("</script") != std::string_view::npos) {
    throw Error("viewer page: " + std::string(name) + " contains '</script' and cannot be inlined");
  }
  return script;
}

std::string html_escaped(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON inside <script type="application/json">: "</" is written "<\/", which JSON reads back as
// the same text, so that no name in the problem can close the element.
std::string embeddable_json(const nlohmann::ordered_json& scene) {
  std::string json = scene.dump();
  for (auto at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3)) {
    json.replace(at, 2, "<\\/");
  }
  return json;
}

}  // namespace

std::string page_html(const nlohmann::ordered_json& scene) {
  const WebAssets& assets = web_assets();
  std::string page = assets.page_template;
  const std::string title = "tenon: " + scene.at("problem").at("name").get<std::string>();
  fill(page, "{{tenon:title}}", html_escaped(title));
  fill(page, "{{tenon:style}}", assets.style);
  fill(page, "{{tenon:scene}}", embeddable_json(scene));
  fill(page, "{{tenon:three}}", inline_script("three.min.js", assets.three));
  fill(page, "{{tenon:orbit-controls}}", inline_script("OrbitControls.js", assets.orbit_controls));
  fill(page, "{{tenon:viewer}}", inline_script("viewer.js", assets.viewer_script));
  return page;
}

void write_page(const std::string& path, const nlohmann::ordered_json& scene) {
  plan::write_file_atomically(path, page_html(scene));
}

}  // namespace tenon::viewer
