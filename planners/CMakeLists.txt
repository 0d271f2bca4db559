# trajsim::planners — motion profiles and kinematics; Eigen (+ NLopt for the B-spline optimizer), no MuJoCo.
find_package(NLopt 2.4 REQUIRED)
add_library(trajsim_planners
  src/result.cpp
  src/request.cpp
  src/profile.cpp
  src/polynomial.cpp
  src/trapezoidal.cpp
  src/scurve.cpp
  src/planner.cpp
  src/joint_trajectory.cpp
  src/via_points.cpp
  src/kinematics.cpp
  src/ur5_ik.cpp
  src/bspline5.cpp
  src/bspline5_optimizer.cpp
)
add_library(trajsim::planners ALIAS trajsim_planners)
if(TRAJSIM_FUZZ)
  target_compile_options(trajsim_planners PRIVATE -fsanitize=fuzzer-no-link)  # libFuzzer's coverage
endif()
set_target_properties(trajsim_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME trajsim_planners)
target_include_directories(trajsim_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(trajsim_planners PUBLIC Eigen3::Eigen PRIVATE NLopt::nlopt)

install(TARGETS trajsim_planners EXPORT trajsimTargets ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
