#!/usr/bin/env bash
# Builds the libFuzzer targets in the sanitizer build (tools/asan-build.sh: clang, ASan +
# UBSan, build-asan/) and runs each for SECONDS (default 60), side by side. Seeds: every
# shipped scenario and the bad-scenario corpus for the parser; one request per family
# (fuzz/seed_planners.py) for the planners; a few via-point paths (fuzz/seed_topp.py) for
# plan_topp; the shipped sweep files for the sweep parser
# (fuzz_sweep); a real sweep's plan.json (fuzz/seed_stored_plan.json) for the plan.json reader
# (fuzz_stored_plan). The corpus grows in build-asan/fuzz/corpus/<target>/,
# crashes land in build-asan/fuzz/crashes/ and are kept as regression inputs in
# fuzz/regressions/<target>/ (replayed first). Exit status: 3 when a kept regression input
# fails, 1 when the search found a new failing input, else 0. Needs clang and
# libclang-rt-14-dev (tools/install-deps.sh).
#   tools/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
tools/asan-build.sh fuzzers
work=build-asan/fuzz
mkdir -p $work/crashes
targets="fuzz_scenario fuzz_planners fuzz_topp fuzz_sweep fuzz_stored_plan"
# seeds, then the kept regression inputs, which must all pass
for target in $targets; do
  corpus=$work/corpus/$target
  mkdir -p "$corpus"
  case $target in
    fuzz_scenario) find scenarios tests/data/bad -name '*.yaml' -exec cp -n {} "$corpus"/ \; && cp -n scenarios/trajectories/*.csv "$corpus"/ ;;
    fuzz_planners) python3 fuzz/seed_planners.py "$corpus" ;;
    fuzz_topp) python3 fuzz/seed_topp.py "$corpus" ;;
    fuzz_sweep) cp -n scenarios/sweeps/*.yaml "$corpus"/ ;;
    fuzz_stored_plan) cp -n fuzz/seed_stored_plan.json "$corpus"/ ;;
  esac
  if [ -d fuzz/regressions/$target ] && ! $work/$target fuzz/regressions/$target/* >/dev/null 2>&1; then
    echo "fuzz: $target fails on a kept regression input (fuzz/regressions/$target/)"
    exit 3
  fi
done
# the searches, side by side (libFuzzer runs one process per target: one core each)
pids=""
for target in $targets; do
  echo "fuzz: $target for ${seconds} s"
  $work/$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix=$work/crashes/"$target"- $work/corpus/$target 2>$work/$target.log &
  pids="$pids $!"
done
status=0
set -- $pids
for target in $targets; do
  if ! wait "$1"; then
    status=1
    echo "fuzz: $target FAILED; the input is in $work/crashes/, the log in $work/$target.log:"
    tail -40 $work/$target.log
  fi
  shift
  echo "fuzz: $target:"
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb|cov:" $work/$target.log | tail -4 || true
done
exit $status
