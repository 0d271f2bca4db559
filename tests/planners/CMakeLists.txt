set(planner_tests
  profile_test
  polynomial_test
  trapezoidal_test
  scurve_test
  scurve_general_test
  joint_trajectory_test
  via_points_test
  kinematics_test
  ur5_ik_test
  bspline5_test
  bspline5_optimizer_test
  bspline5_lifted_test
  bspline5_reduced_test
  planner_test
  request_test
  result_test
  shaper_test
  stop_test
  topp_test
)
foreach(t IN LISTS planner_tests)
  trajsim_add_test(${t} SOURCES ${t}.cpp LIBS trajsim::planners LABEL unit)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endforeach()
# the lifted B-spline problem is internal: its header sits in planners/src
target_include_directories(bspline5_lifted_test PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
target_include_directories(bspline5_reduced_test PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
# the Ruckig reference data under tests/data/ruckig/
target_compile_definitions(scurve_general_test PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
