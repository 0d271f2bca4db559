# libFuzzer targets (clang only), in the sanitizer build:
#   CC=clang CXX=clang++ cmake -S . -B build-asan -DTRAJSIM_SANITIZE=ON -DTRAJSIM_FUZZ=ON
# (tools/fuzz.sh and tools/sanitize.sh configure it alike; fuzz.sh runs each target for a
# bounded time). -DTRAJSIM_FUZZ=ON alone builds these and the planners only.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TRAJSIM_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is part of clang")
endif()

# the planner factories
add_executable(fuzz_planners fuzz_planners.cpp)
target_link_libraries(fuzz_planners PRIVATE trajsim::planners)
target_link_options(fuzz_planners PRIVATE -fsanitize=fuzzer)

# the time-optimal path parameterization on a spline through arbitrary via points
add_executable(fuzz_topp fuzz_topp.cpp)
target_link_libraries(fuzz_topp PRIVATE trajsim::planners)
target_link_options(fuzz_topp PRIVATE -fsanitize=fuzzer)

# the scenario parser: the scenario area (with the path resolution it calls: glyph, IK),
# instrumented for coverage (sim/CMakeLists.txt), without the rest of the simulation
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(fuzz_scenario PRIVATE trajsim::scenario)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)

# the sweep-file parser (scenario area too), its base scenarios from the source tree
add_executable(fuzz_sweep fuzz_sweep.cpp)
target_compile_options(fuzz_sweep PRIVATE -fsanitize=fuzzer-no-link)
target_compile_definitions(fuzz_sweep PRIVATE TRAJSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_sweep PRIVATE trajsim::scenario)
target_link_options(fuzz_sweep PRIVATE -fsanitize=fuzzer)

# all of them, as one goal (tools/fuzz.sh: cmake --build build-asan --target fuzzers)
add_custom_target(fuzzers)
add_dependencies(fuzzers fuzz_planners fuzz_topp fuzz_scenario fuzz_sweep)

# a stored plan.json (the campaign area: only next to the simulation, TRAJSIM_SANITIZE)
if(TARGET trajsim_campaign)
  add_executable(fuzz_stored_plan fuzz_stored_plan.cpp)
  target_compile_options(fuzz_stored_plan PRIVATE -fsanitize=fuzzer-no-link)
  target_link_libraries(fuzz_stored_plan PRIVATE trajsim::campaign)
  target_link_options(fuzz_stored_plan PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_stored_plan)
endif()
