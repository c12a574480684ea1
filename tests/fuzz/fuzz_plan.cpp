// libFuzzer target: plan text in, a plan document or an input error out; a plan that is read
// must also survive writing and reading again unchanged. Anything else (a crash, a sanitizer
// report, a leak, an exception that is not tenon's own refusal of bad input, or a changed round
// trip) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tenon/core/error.h"
#include "tenon/plan/plan_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = tenon::plan::to_json(tenon::plan::parse_plan(text, "fuzz.json"));
  } catch (const tenon::Error& e) {
    if (e.kind() != tenon::ErrorKind::kInput) {
      std::fprintf(stderr, "fuzz_plan: refused as a %s error, not an input error: %s\n",
                   std::string(tenon::to_string(e.kind())).c_str(), e.what());
      std::abort();
    }
    return 0;
  }
  const std::string rewritten =
      tenon::plan::to_json(tenon::plan::parse_plan(written, "written.json"));
  if (rewritten != written) {
    std::fprintf(stderr, "fuzz_plan: the plan changed when written and read again:\n%s\n---\n%s\n",
                 written.c_str(), rewritten.c_str());
    std::abort();
  }
  return 0;
}
