// libFuzzer target: plan text in, a plan document or an input error out; a plan that is read
// must also be read back from what the writer makes of it, as the same plan. Anything else (a
// crash, a sanitizer report, a leak, an exception that is not tenon's own refusal of bad input,
// or a changed round trip) is a finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "tenon/core/error.h"
#include "tenon/plan/plan_json.h"

namespace {

using nlohmann::json;

// The same document, numbers equal up to rounding: a pose is kept as a rotation matrix, so its
// quaternion comes back from the writer a few ulps off.
bool same_plan_text(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)});
  }
  if (a.type() != b.type() || a.size() != b.size()) return false;
  if (a.is_array()) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!same_plan_text(a[i], b[i])) return false;
    }
    return true;
  }
  if (a.is_object()) {
    for (auto entry = a.begin(); entry != a.end(); ++entry) {
      if (!b.contains(entry.key()) || !same_plan_text(entry.value(), b[entry.key()])) return false;
    }
    return true;
  }
  return a == b;
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_plan: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = tenon::plan::to_json(tenon::plan::parse_plan(text, "fuzz.json"));
  } catch (const tenon::Error& e) {
    if (e.kind() != tenon::ErrorKind::kInput) {
      finding("refused as an error other than an input error", e.what());
    }
    return 0;
  }
  std::string rewritten;
  try {
    rewritten = tenon::plan::to_json(tenon::plan::parse_plan(written, "written.json"));
  } catch (const tenon::Error& e) {
    finding("the writer's text of a plan that was read is refused",
            std::string(e.what()) + "\n" + written);
  }
  if (!same_plan_text(json::parse(written), json::parse(rewritten))) {
    finding("the plan changed when written and read again", written + "\n---\n" + rewritten);
  }
  return 0;
}
