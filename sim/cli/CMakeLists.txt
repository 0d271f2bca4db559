# the trajsim executables: thin, they only parse and call the libraries. `trajsim` links the
# planners only and runs plan, ik and --version; with the simulation library built,
# `trajsim-sim` beside it has every command, and `trajsim` hands it every other command
# line (main.cpp), so that the calculator does not pay the simulation libraries' start-up
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# the planner commands, compiled once for both executables
add_library(trajsim_cli_planning OBJECT cli_util.cpp plan_command.cpp ik_command.cpp)
target_link_libraries(trajsim_cli_planning PUBLIC trajsim::planners trajsim::io CLI11::CLI11 nlohmann_json::nlohmann_json)
# CLI11 and nlohmann/json (~5 s of parsing each) once per target's sources
target_precompile_headers(trajsim_cli_planning PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)

add_executable(trajsim main.cpp)
set_target_properties(trajsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(trajsim PRIVATE trajsim_cli_planning)
install(TARGETS trajsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the simulation commands exist when the simulation library is built
if(TARGET trajsim_sim)
  add_executable(trajsim-sim main.cpp run_command.cpp compare_command.cpp check_command.cpp render_flags.cpp
    sweep_command.cpp merge_command.cpp map_command.cpp tune_command.cpp metrics_command.cpp inspect_command.cpp)
  set_target_properties(trajsim-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(trajsim-sim PRIVATE trajsim_cli_planning trajsim::sim)
  target_compile_definitions(trajsim-sim PRIVATE TRAJSIM_HAVE_SIM=1)
  target_precompile_headers(trajsim-sim PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
  # trajsim execs it from its own directory (bin/ in the build and in an installed tree)
  target_compile_definitions(trajsim PRIVATE TRAJSIM_SIM_EXECUTABLE="trajsim-sim")
  add_dependencies(trajsim trajsim-sim)
  install(TARGETS trajsim-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
