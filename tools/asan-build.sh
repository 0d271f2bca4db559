#!/usr/bin/env bash
# Configures and builds build-asan/: clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# the unit tests and the libFuzzer targets in one tree (tools/sanitize.sh runs the tests,
# tools/fuzz.sh the fuzzers). Builds TARGET (fuzzers: both fuzz targets), or everything.
#   tools/asan-build.sh [TARGET]
# -O1 -g1: line numbers in the reports; -O0 runs the Eigen-heavy tests (IK, the B-spline
# optimizer, the Omega runs) many times slower, and even the tests' own sources at -O0
# doubled the B-spline optimizer test's time.
# clang: it compiles these instrumented sources in about 2/3 of g++'s time. A build-asan/
# configured with another compiler is started afresh (CMake cannot switch).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' build-asan/CMakeCache.txt; then
  rm -rf build-asan
fi
CC=clang CXX=clang++ cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" \
  -DCMAKE_C_FLAGS="-O1 -g1" -DTRAJSIM_SANITIZE=ON -DTRAJSIM_FUZZ=ON -DTRAJSIM_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j "$jobs" ${1:+--target "$1"}
