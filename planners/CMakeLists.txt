# trajsim::planners — motion profiles and kinematics; Eigen (+ NLopt and IPOPT for the B-spline optimizer), no MuJoCo.
find_package(NLopt 2.4 REQUIRED)
# IPOPT (with MUMPS): the B-spline optimizer's sparse interior-point solve
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(trajsim_planners
  src/result.cpp
  src/request.cpp
  src/profile.cpp
  src/polynomial.cpp
  src/trapezoidal.cpp
  src/scurve.cpp
  src/scurve_general.cpp
  src/planner.cpp
  src/joint_trajectory.cpp
  src/via_points.cpp
  src/kinematics.cpp
  src/ur5_ik.cpp
  src/bspline5.cpp
  src/bspline5_optimizer.cpp
  src/bspline5_lifted.cpp
  src/bspline5_reduced.cpp
  src/shaper.cpp
  src/stop.cpp
  src/topp.cpp
)
add_library(trajsim::planners ALIAS trajsim_planners)
if(TRAJSIM_FUZZ)
  # libFuzzer's coverage on the per-axis factories (fuzz/fuzz_planners.cpp) and on what a
  # scenario's parsing reaches (fuzz/fuzz_scenario.cpp: multi-axis and via-point planning, the
  # UR5's IK for a Cartesian path). The B-spline optimizer, which only a run calls, stays
  # uninstrumented: instrumented, its sanitizer tests ran 2x slower
  set_source_files_properties(src/result.cpp src/request.cpp src/profile.cpp src/polynomial.cpp
    src/trapezoidal.cpp src/scurve.cpp src/scurve_general.cpp src/planner.cpp src/joint_trajectory.cpp src/via_points.cpp
    src/kinematics.cpp src/ur5_ik.cpp src/shaper.cpp src/stop.cpp src/topp.cpp
    PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
endif()
set_target_properties(trajsim_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME trajsim_planners)
target_include_directories(trajsim_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# NLopt and IPOPT are private, but this is a static library: a consumer's link gets them as $<LINK_ONLY:...>
target_link_libraries(trajsim_planners PUBLIC Eigen3::Eigen PRIVATE NLopt::nlopt PkgConfig::IPOPT)
# public headers use C++20 (std::span in kinematics.hpp)
target_compile_features(trajsim_planners PUBLIC cxx_std_20)
# Eigen parsed once for the library's sources, not once per file
target_precompile_headers(trajsim_planners PRIVATE <Eigen/Core> <Eigen/Geometry> <algorithm> <cmath>
  <optional> <string> <vector>)

install(TARGETS trajsim_planners EXPORT trajsimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set_property(GLOBAL APPEND PROPERTY TRAJSIM_INSTALLED_AREAS planners)
