# end-to-end tests of the trajsim executable: exit codes, JSON and CSV contracts
find_package(nlohmann_json 3 REQUIRED)

# trajsim_cli_test(NAME [LIBS...]): tests/cli/NAME.cpp, run against the built trajsim
# (TRAJSIM_BIN; models/ and scenarios/ found through TRAJSIM_DEFAULT_SOURCE_DIR), built after it
function(trajsim_cli_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  trajsim_add_test(${name} SOURCES ${name}.cpp LIBS ${ARG_LIBS} LABEL cli)
  target_compile_definitions(${name} PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(${name} trajsim)
endfunction()

trajsim_cli_test(plan_command_test LIBS nlohmann_json::nlohmann_json)
if(TARGET trajsim-sim)
  # plan --robot runs in trajsim-sim (the robot's dynamics)
  target_compile_definitions(plan_command_test PRIVATE TRAJSIM_HAVE_SIM=1)
endif()
trajsim_cli_test(ik_command_test LIBS trajsim::planners nlohmann_json::nlohmann_json)

if(TARGET trajsim_sim)
  # the hand-over from trajsim to trajsim-sim
  trajsim_cli_test(main_test)
  target_compile_definitions(main_test PRIVATE TRAJSIM_SIM_BIN="$<TARGET_FILE:trajsim-sim>")
  add_dependencies(main_test trajsim-sim)
  trajsim_cli_test(run_command_test LIBS nlohmann_json::nlohmann_json)
  # residual and map
  trajsim_cli_test(map_command_test)
  # compare: the comparison and Pareto tables
  trajsim_cli_test(compare_command_test LIBS nlohmann_json::nlohmann_json)
  # check: exit codes and JUnit
  trajsim_cli_test(check_command_test LIBS nlohmann_json::nlohmann_json)
  # sweep: reads run.h5 back through trajsim::records
  trajsim_cli_test(sweep_command_test LIBS trajsim::records)
  # merge: shards of a sweep joined
  trajsim_cli_test(merge_command_test)
  # inspect: a model's report; a third-party arm fixed by it and run
  trajsim_cli_test(inspect_command_test LIBS nlohmann_json::nlohmann_json)
  # metrics: the column definitions, the same in --help and the docs
  trajsim_cli_test(metrics_command_test)
  # tune: the oscillator's known optimum, bad input
  trajsim_cli_test(tune_command_test)
  # SIGKILL in the middle of a run: no truncated file under a final name
  trajsim_cli_test(kill_test)
endif()
