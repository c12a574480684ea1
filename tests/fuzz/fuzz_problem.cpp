// libFuzzer target: problem text in, a loaded problem or an input error out. Anything else (a
// crash, a sanitizer report, a leak, an exception that is not tenon's own refusal of bad input,
// or a refusal with another exit code) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tenon/core/error.h"
#include "tenon/io/problem_yaml.h"

namespace {

// Mesh paths in the seeds (block_15mm.stl) resolve against this problem file's folder.
const std::string kProblemName = std::string(TENON_SOURCE_DIR) + "/tests/data/fuzz-input.yaml";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // discretization.max_candidates is the explicit override of the work cap: a file that sets it
  // asks for as much work as it likes (a fine grasp step then takes minutes, by consent). The
  // promise under test is the bound at the default cap, so such inputs are not run.
  if (text.find("max_candidates") != std::string::npos) return 0;
  try {
    (void)tenon::io::load_problem_from_string(text, kProblemName);
  } catch (const tenon::Error& e) {
    if (e.kind() != tenon::ErrorKind::kInput) {
      std::fprintf(stderr, "fuzz_problem: refused as a %s error, not an input error: %s\n",
                   std::string(tenon::to_string(e.kind())).c_str(), e.what());
      std::abort();
    }
  }
  return 0;
}
