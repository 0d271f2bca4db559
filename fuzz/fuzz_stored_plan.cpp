// libFuzzer target: a sweep's stored plan.json (parse_stored_plan, what `merge` and
// `--resume` read) fed arbitrary bytes. It must return a plan or an error, never crash,
// throw or expand a grid beyond kMaxSweepRuns; an error starts with the source name. Seeds:
// the plan.json of a real sweep (fuzz/seed_stored_plan.json).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "trajsim/campaign/parallel_sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto plan = trajsim::sim::parse_stored_plan(text, "fuzz/plan.json");
  if (!plan) {
    if (plan.error().message.rfind("fuzz/plan.json: ", 0) != 0) {
      std::fprintf(stderr, "error does not name the file: %s\n", plan.error().message.c_str());
      std::abort();
    }
  } else if (plan->runs.size() > trajsim::sim::kMaxSweepRuns || plan->shard.index >= plan->shard.count) {
    std::fprintf(stderr, "accepted a plan of %zu runs, shard %zu/%zu\n", plan->runs.size(), plan->shard.index,
                 plan->shard.count);
    std::abort();
  }
  return 0;
}
