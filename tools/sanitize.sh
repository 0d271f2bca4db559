#!/usr/bin/env bash
# Builds trajsim and its unit tests with clang's AddressSanitizer + UndefinedBehaviorSanitizer
# into build-asan/ and runs the tests there. Rendering, video, plot and report tests are
# left out (-E below; their unbuilt targets show as *_NOT_BUILT): they exercise OSMesa's
# llvmpipe, ffmpeg, gnuplot and chromium, code not ours, at many times the cost under ASan.
# Extra arguments go to ctest.
#   tools/sanitize.sh [-R PATTERN]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# clang, -O1 -g1: line numbers in the reports; clang compiles these instrumented sources in
# about 2/3 of g++'s time (62 s vs 99 s for run_scenario.cpp on a loaded machine). -O0 compiles
# in 0.55-0.75 of -O1's time but runs the Eigen-heavy tests (IK, the B-spline optimizer, the
# Omega runs) many times slower: its whole job took longer. A build-asan/ configured with
# another compiler is started afresh (CMake cannot switch).
if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' build-asan/CMakeCache.txt; then
  rm -rf build-asan
fi
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" \
  -DCMAKE_C_FLAGS="-O1 -g1" -DTRAJSIM_SANITIZE=ON -DTRAJSIM_BUILD_BENCH=OFF >/dev/null
# everything but the rendering tests (EXCLUDE_FROM_ALL under TRAJSIM_SANITIZE: tests/sim/CMakeLists.txt),
# in one make invocation so that both cores stay busy (a list of --target goals builds them one by one)
cmake --build build-asan -j "$jobs"
# leaks are reported too (LeakSanitizer), every UB report is fatal (-fno-sanitize-recover)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j "$jobs" \
  -E "Renderer|Video|Plots|Report|RenderedComparison|RenderWrites|_NOT_BUILT" "$@"
