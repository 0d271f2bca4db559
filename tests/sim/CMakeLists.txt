# Tests of the simulation areas: tests/sim/<area>/<file>_test.cpp tests sim/<area>/src/<file>.cpp
# (tests/sim/layout_test.cpp checks that every source has one). Each links only the areas it
# uses, so a scenario, summary or metrics test does not link OSMesa, HDF5 or MuJoCo.
#
# trajsim_sim_test(AREA NAME LIBS... LABEL L): tests/sim/AREA/NAME.cpp
function(trajsim_sim_test area name)
  cmake_parse_arguments(ARG "" "LABEL" "LIBS" ${ARGN})
  trajsim_add_test(${name} SOURCES ${area}/${name}.cpp LIBS ${ARG_LIBS} LABEL ${ARG_LABEL})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # where models/ lives when TRAJSIM_SOURCE_DIR is not set (running a test binary by hand)
  target_compile_definitions(${name} PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# the areas' include rules and the tests' mirror of the sources, read off the source tree
trajsim_add_test(layout_test SOURCES layout_test.cpp LABEL unit)
target_include_directories(layout_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(layout_test PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

trajsim_sim_test(io atomic_path_test LIBS trajsim::io LABEL unit)
trajsim_sim_test(io subprocess_test LIBS trajsim::io LABEL unit)
trajsim_sim_test(io input_file_test LIBS trajsim::io LABEL unit)
trajsim_sim_test(io directory_lock_test LIBS trajsim::io LABEL unit)
trajsim_sim_test(io text_test LIBS trajsim::io LABEL unit)

trajsim_sim_test(scenario scenario_test LIBS trajsim::scenario LABEL unit)
trajsim_sim_test(scenario sweep_plan_test LIBS trajsim::scenario LABEL unit)
trajsim_sim_test(scenario cartesian_path_test LIBS trajsim::scenario LABEL unit)
trajsim_sim_test(scenario glyph_test LIBS trajsim::scenario trajsim::metrics LABEL unit)
trajsim_sim_test(scenario samples_file_test LIBS trajsim::scenario LABEL unit)
trajsim_sim_test(scenario joint_limits_file_test LIBS trajsim::scenario LABEL unit)

trajsim_sim_test(metrics metrics_test LIBS trajsim::metrics LABEL unit)
trajsim_sim_test(metrics measured_jerk_test LIBS trajsim::metrics LABEL unit)
trajsim_sim_test(metrics path_deviation_test LIBS trajsim::metrics LABEL unit)
trajsim_sim_test(metrics vibration_test LIBS trajsim::metrics LABEL unit)

trajsim_sim_test(model robot_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model model_inspection_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model urdf_import_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model urdf_overlay_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model mesh_import_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model mjcf_writer_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model body_kinematics_test LIBS trajsim::model LABEL unit)
trajsim_sim_test(model compliance_test LIBS trajsim::campaign LABEL physics)

trajsim_sim_test(physics runner_test LIBS trajsim::physics LABEL physics)
trajsim_sim_test(physics modal_test LIBS trajsim::campaign LABEL physics)
trajsim_sim_test(physics controller_test LIBS trajsim::physics LABEL physics)
trajsim_sim_test(physics path_dynamics_test LIBS trajsim::physics LABEL physics)
# the runner against the closed-form damped oscillator (no source of its own: a cross-check)
trajsim_sim_test(physics oscillator_test LIBS trajsim::campaign LABEL physics)

trajsim_sim_test(records h5_recorder_test LIBS trajsim::records LABEL unit)
trajsim_sim_test(records summary_test LIBS trajsim::records LABEL unit)
trajsim_sim_test(records results_table_test LIBS trajsim::records LABEL unit)
trajsim_sim_test(records sha256_test LIBS trajsim::records LABEL unit)

trajsim_sim_test(campaign run_scenario_test LIBS trajsim::campaign LABEL physics)
trajsim_sim_test(campaign residual_test LIBS trajsim::campaign LABEL unit)
trajsim_sim_test(campaign compare_test LIBS trajsim::campaign LABEL physics)
trajsim_sim_test(campaign parallel_sweep_test LIBS trajsim::campaign LABEL physics)
trajsim_sim_test(campaign tune_test LIBS trajsim::campaign LABEL physics)
# the optimizer only (no simulation): the Pareto rows against the scenario's own plan
trajsim_sim_test(campaign pareto_test LIBS trajsim::campaign LABEL unit)

trajsim_sim_test(render renderer_test LIBS trajsim::render LABEL render)
trajsim_sim_test(render video_test LIBS trajsim::render LABEL render)
trajsim_sim_test(render fxaa_test LIBS trajsim::render LABEL render)
# frames from worker processes; its last test renders, through the internal OSMesa loader
trajsim_sim_test(render frame_workers_test LIBS trajsim::render LABEL render)
target_include_directories(frame_workers_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/render/src ${OSMESA_INCLUDE_DIRS})
trajsim_sim_test(render render_run_test LIBS trajsim::render trajsim::campaign LABEL render)
trajsim_sim_test(render plots_test LIBS trajsim::render LABEL render)
trajsim_sim_test(render advantage_map_test LIBS trajsim::render LABEL unit)
trajsim_sim_test(render report_test LIBS trajsim::render trajsim::campaign LABEL render)
# the run-time loader of OSMesa, through its internal header; and the executable's links (ldd)
trajsim_sim_test(render osmesa_api_test LIBS trajsim::render LABEL render)
target_include_directories(osmesa_api_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/render/src ${OSMESA_INCLUDE_DIRS})
target_compile_definitions(osmesa_api_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
  TRAJSIM_SIM_BIN="$<TARGET_FILE:trajsim-sim>")
add_dependencies(osmesa_api_test trajsim)

# the sanitizer build (tools/sanitize.sh) leaves out the tests that exercise OSMesa's
# llvmpipe, ffmpeg, gnuplot and chromium (code not ours, many times slower under ASan); they
# show in ctest as *_NOT_BUILT, which sanitize.sh does not run
# and the long simulations (closed-form and cross-model checks of the physics: seconds each
# in the normal build, several times that instrumented); the runner and controller tests and
# the CLI tests (run, compare, check, sweep end to end) still drive that code under ASan
if(TRAJSIM_SANITIZE)
  set_target_properties(renderer_test video_test fxaa_test frame_workers_test render_run_test plots_test report_test osmesa_api_test
                        PROPERTIES EXCLUDE_FROM_ALL ON)
  set_target_properties(modal_test oscillator_test compliance_test run_scenario_test compare_test parallel_sweep_test
                        tune_test PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# the HDF5 test reads run.h5 through the C API too
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(h5_recorder_test PRIVATE HDF5::HDF5)

# the URDF importer's parts are tested through their internal headers in sim/model/src (the
# overlay, the meshes, the MJCF writer); the overlay's and the writer's use urdfdom's and
# TinyXML's types
find_package(urdfdom REQUIRED)
foreach(t urdf_overlay_test mesh_import_test mjcf_writer_test)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/sim/model/src)
endforeach()
target_link_libraries(urdf_overlay_test PRIVATE urdfdom::urdfdom_model)
target_link_libraries(mjcf_writer_test PRIVATE urdfdom::urdfdom_model)
