# The simulation side of trajsim, one static library per area (docs/ARCHITECTURE.md "Areas"):
#
#   io        atomic files, subprocesses, text helpers, version      -> planners' error type
#   scenario  scenario, sweep and path readers (one YAML reader)      -> io, planners
#   metrics   metrics over the sample stream, path deviation, jerk,   -> planners' error type
#             the hold window's ring-down fit
#   model     robot, URDF import, body kinematics, compliance         -> scenario, io
#   physics   controllers, runner, closed-loop modes, path dynamics   -> model, metrics
#   records   run.h5, summary.json, comparison data, results tables  -> metrics, io
#   campaign  run_scenario, compare, pareto, sweeps, residual curves  -> everything above
#   render    renderer, video, plots, report, advantage maps          -> model, records, io
#   cli       the trajsim executable (sim/cli)                        -> all
#
# An area may include only the headers of the areas it links (each target's include
# directory is its own folder's include/), so the link lists below are the dependency rules;
# tests/sim/layout_test.cpp checks every include line against the same table.
#
# io is MuJoCo-free and always built (the CLI's plan and ik use it); scenario and metrics
# are MuJoCo-free too and built with the simulation or the fuzzers; the rest needs MuJoCo.

# trajsim_add_area(NAME SOURCES... [PUBLIC deps...] [PRIVATE deps...]): the library
# trajsim_<NAME> (alias and export name trajsim::<NAME>) from sim/<NAME>/src, headers in
# sim/<NAME>/include/trajsim/<NAME>/
function(trajsim_add_area name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/)
  add_library(trajsim_${name} ${ARG_SOURCES})
  add_library(trajsim::${name} ALIAS trajsim_${name})
  set_target_properties(trajsim_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME trajsim_${name})
  target_include_directories(trajsim_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${name}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(trajsim_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_features(trajsim_${name} PUBLIC cxx_std_20)
  install(TARGETS trajsim_${name} EXPORT trajsimTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${name}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  # the config's component list (cmake/trajsimConfig.cmake.in)
  set_property(GLOBAL APPEND PROPERTY TRAJSIM_INSTALLED_AREAS ${name})
endfunction()

trajsim_add_area(io SOURCES atomic_path.cpp subprocess.cpp input_file.cpp directory_lock.cpp text.cpp PUBLIC trajsim::planners)
# trajsim/io/version.hpp: the project's version, from project(VERSION)
configure_file(io/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/trajsim/io/version.hpp @ONLY)
target_include_directories(trajsim_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/trajsim/io/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trajsim/io)

if(TRAJSIM_BUILD_SIM OR TRAJSIM_FUZZ)
  find_package(yaml-cpp REQUIRED)
  trajsim_add_area(scenario SOURCES scenario.cpp sweep_plan.cpp cartesian_path.cpp glyph.cpp samples_file.cpp
    joint_limits_file.cpp
    PUBLIC trajsim::io trajsim::planners Eigen3::Eigen PRIVATE yaml-cpp)
  trajsim_add_area(metrics SOURCES metrics.cpp measured_jerk.cpp path_deviation.cpp vibration.cpp
    PUBLIC trajsim::planners Eigen3::Eigen)
  if(TRAJSIM_FUZZ)
    # libFuzzer's coverage on what a scenario's parsing reaches (fuzz/fuzz_scenario.cpp)
    set_source_files_properties(
      scenario/src/scenario.cpp scenario/src/sweep_plan.cpp scenario/src/cartesian_path.cpp scenario/src/glyph.cpp
      PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
  endif()
endif()

if(TRAJSIM_BUILD_SIM)
  find_package(mujoco 2.2.2 REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(assimp REQUIRED)
  find_package(HDF5 REQUIRED COMPONENTS C CXX)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(Threads REQUIRED)
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 (records/sha256.hpp)
  # rendering: OSMesa (headless OpenGL) and zlib (PNG); GLOBAL so bench/ can link it too
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)
  find_package(ZLIB REQUIRED)

  # Debian's mujoco 2.2.2 package lists /usr/include/libqhull_r/ as an include
  # directory without shipping it (MuJoCo's public headers never use qhull), and
  # CMake refuses imported targets with missing include paths: keep existing ones.
  get_target_property(_trajsim_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  if(_trajsim_mujoco_includes)
    set(_trajsim_existing "")
    foreach(_dir IN LISTS _trajsim_mujoco_includes)
      if(EXISTS "${_dir}")
        list(APPEND _trajsim_existing "${_dir}")
      endif()
    endforeach()
    set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_trajsim_existing}")
  endif()

  trajsim_add_area(model SOURCES robot.cpp model_inspection.cpp urdf_import.cpp urdf_overlay.cpp mesh_import.cpp mjcf_writer.cpp
    body_kinematics.cpp compliance.cpp
    PUBLIC trajsim::scenario mujoco::mujoco Eigen3::Eigen
    PRIVATE trajsim::io urdfdom::urdfdom_model assimp::assimp)
  trajsim_add_area(physics SOURCES controller.cpp runner.cpp modal.cpp path_dynamics.cpp
    PUBLIC trajsim::model trajsim::metrics)
  trajsim_add_area(records SOURCES h5_recorder.cpp summary.cpp results_table.cpp sha256.cpp
    PUBLIC trajsim::metrics trajsim::io nlohmann_json::nlohmann_json PRIVATE HDF5::HDF5 OpenSSL::Crypto)
  trajsim_add_area(campaign SOURCES run_scenario.cpp compare.cpp pareto.cpp parallel_sweep.cpp residual.cpp tune.cpp
    PUBLIC trajsim::physics trajsim::records trajsim::scenario nlohmann_json::nlohmann_json Threads::Threads
    PRIVATE trajsim::io yaml-cpp)
  if(TRAJSIM_FUZZ)
    # coverage for fuzz/fuzz_stored_plan.cpp: the plan.json reader
    set_source_files_properties(campaign/src/parallel_sweep.cpp
      PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
  endif()
  # OSMesa is loaded at run time by the first renderer (render/src/osmesa_api.hpp): its headers
  # only at build time, so that no other command maps it (and LLVM) at start-up
  trajsim_add_area(render SOURCES renderer.cpp osmesa_api.cpp frame_workers.cpp fxaa.cpp video.cpp plots.cpp report.cpp render_run.cpp
    advantage_map.cpp PUBLIC trajsim::records trajsim::model PRIVATE trajsim::io ZLIB::ZLIB ${CMAKE_DL_LIBS})
  target_include_directories(trajsim_render PRIVATE ${OSMESA_INCLUDE_DIRS})

  # the headers nearly every source includes, parsed once per area instead of once per file
  foreach(area model physics records campaign render)
    target_precompile_headers(trajsim_${area} PRIVATE <Eigen/Core> <Eigen/Geometry> <mujoco/mujoco.h>
      <nlohmann/json.hpp> <filesystem> <optional> <string> <vector>)
  endforeach()

  # trajsim::sim: every area, for a consumer that wants the whole simulation
  add_library(trajsim_sim INTERFACE)
  add_library(trajsim::sim ALIAS trajsim_sim)
  set_target_properties(trajsim_sim PROPERTIES EXPORT_NAME sim)
  target_link_libraries(trajsim_sim INTERFACE trajsim::io trajsim::scenario trajsim::metrics trajsim::model
    trajsim::physics trajsim::records trajsim::campaign trajsim::render)
  install(TARGETS trajsim_sim EXPORT trajsimTargets)
  set_property(GLOBAL APPEND PROPERTY TRAJSIM_INSTALLED_AREAS sim)
endif()

if(NOT TRAJSIM_FUZZ OR TRAJSIM_SANITIZE)  # a fuzzing build alone makes the fuzz targets only
  add_subdirectory(cli)
endif()
