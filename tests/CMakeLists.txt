find_package(GTest REQUIRED)
include(GoogleTest)

# One precompiled header for every test executable: GoogleTest, Eigen and the standard
# headers, parsed once instead of once per test file. A test file's compile time is nearly
# all front end (kinematics_test.cpp: 11.6 s at -O3, 11.5 s at -O1, 13.0 s at -O0), so this,
# not a lower optimization level, is what shortens it (by ~2 s of its ~12-17 s). Every test
# target reuses it, so they share its flags.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp "// the precompiled header's own translation unit\n")
add_library(trajsim_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
target_link_libraries(trajsim_test_pch PRIVATE GTest::gtest Eigen3::Eigen)
target_precompile_headers(trajsim_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
  <algorithm> <cmath> <filesystem> <optional> <random> <string> <vector>)

# trajsim_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, registered with CTest
function(trajsim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_precompile_headers(${name} REUSE_FROM trajsim_test_pch)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TRAJSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(planners)
add_subdirectory(cli)
if(TRAJSIM_BUILD_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
