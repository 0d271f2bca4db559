# libFuzzer targets (clang only), in the sanitizer build:
#   CC=clang CXX=clang++ cmake -S . -B build-asan -DTRAJSIM_SANITIZE=ON -DTRAJSIM_FUZZ=ON
# (tools/fuzz.sh and tools/sanitize.sh configure it alike; fuzz.sh runs each target for a
# bounded time). -DTRAJSIM_FUZZ=ON alone builds these and the planners only.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TRAJSIM_FUZZ needs clang (CC=clang CXX=clang++): libFuzzer is part of clang")
endif()
find_package(yaml-cpp REQUIRED)

# the planner factories
add_executable(fuzz_planners fuzz_planners.cpp)
target_link_libraries(fuzz_planners PRIVATE trajsim::planners)
target_link_options(fuzz_planners PRIVATE -fsanitize=fuzzer)

# the scenario parser: its source files (and the path resolution it calls: glyph, IK),
# without the rest of the simulation library
add_executable(fuzz_scenario fuzz_scenario.cpp ${PROJECT_SOURCE_DIR}/sim/src/scenario.cpp
  ${PROJECT_SOURCE_DIR}/sim/src/cartesian_path.cpp ${PROJECT_SOURCE_DIR}/sim/src/glyph.cpp)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/sim/include)
target_link_libraries(fuzz_scenario PRIVATE trajsim::planners yaml-cpp)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)

# both, as one goal (tools/fuzz.sh: cmake --build build-asan --target fuzzers)
add_custom_target(fuzzers)
add_dependencies(fuzzers fuzz_planners fuzz_scenario)
