// libFuzzer target: the sweep-file parser fed arbitrary text, its base scenario the
// shipped scenarios' (scenario: ../X.yaml resolves against scenarios/sweeps/, as in the
// shipped sweep files, which are the seeds). It must return a plan or an error, never
// crash, hang or throw; an error is one line that starts with the source name; a plan
// holds at most kMaxSweepRuns runs.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "trajsim/scenario/sweep_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto plan = trajsim::sim::parse_sweep_plan(text, "fuzz_sweep.yaml", TRAJSIM_SOURCE_DIR "/scenarios/sweeps");
  if (!plan) {
    const std::string& m = plan.error().message;
    if (m.rfind("fuzz_sweep.yaml", 0) != 0 && m.find("scenarios/") == std::string::npos) {
      std::fprintf(stderr, "error names neither the sweep file nor its scenario: %s\n", m.c_str());
      std::abort();
    }
    if (m.find('\n') != std::string::npos) {
      std::fprintf(stderr, "error is more than one line: %s\n", m.c_str());
      std::abort();
    }
  } else if (plan->runs.size() > trajsim::sim::kMaxSweepRuns) {
    std::fprintf(stderr, "%zu runs, beyond the limit\n", plan->runs.size());
    std::abort();
  }
  return 0;
}
