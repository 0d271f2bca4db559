find_package(GTest REQUIRED)
include(GoogleTest)

# The test executables' own code (assertions, case generators, the expected values) is
# compiled at TRAJSIM_TESTS_OPT, the code under test at the build's level: the heavy work
# runs in the libraries, and -O1 compiles a GoogleTest file in ~3/4 of -O3's time (-O0, the
# sanitizer build's choice, in ~1/2). Optimization levels do not change floating-point
# results here (no -ffast-math), so no expected value depends on it.
set(TRAJSIM_TESTS_OPT "-O1" CACHE STRING "Optimization flag for the test executables' own sources")

# trajsim_add_test(NAME SOURCES... LIBS ...): one GoogleTest executable, registered with CTest
function(trajsim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${TRAJSIM_TESTS_OPT})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TRAJSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

add_subdirectory(planners)
add_subdirectory(cli)
if(TRAJSIM_BUILD_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
