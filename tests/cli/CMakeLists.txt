# end-to-end tests of the trajsim executable: exit codes, JSON and CSV contracts
find_package(nlohmann_json 3 REQUIRED)
trajsim_add_test(plan_command_test SOURCES plan_command_test.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
target_compile_definitions(plan_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                                                     TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET trajsim-sim)
  # plan --robot runs in trajsim-sim (the robot's dynamics)
  target_compile_definitions(plan_command_test PRIVATE TRAJSIM_HAVE_SIM=1)
endif()
target_include_directories(plan_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(plan_command_test trajsim)
trajsim_add_test(ik_command_test SOURCES ik_command_test.cpp LIBS trajsim::planners nlohmann_json::nlohmann_json LABEL cli)
target_compile_definitions(ik_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>")
target_include_directories(ik_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(ik_command_test trajsim)

if(TARGET trajsim_sim)
  # the hand-over from trajsim to trajsim-sim
  trajsim_add_test(main_test SOURCES main_test.cpp LABEL cli)
  target_compile_definitions(main_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
    TRAJSIM_SIM_BIN="$<TARGET_FILE:trajsim-sim>" TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(main_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(main_test trajsim trajsim-sim)
  trajsim_add_test(run_command_test SOURCES run_command_test.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
  target_compile_definitions(run_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(run_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(run_command_test trajsim)
  # residual and map
  trajsim_add_test(map_command_test SOURCES map_command_test.cpp LABEL cli)
  target_compile_definitions(map_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>")
  target_include_directories(map_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(map_command_test trajsim)
  # compare: the comparison and Pareto tables
  trajsim_add_test(compare_command_test SOURCES compare_command_test.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
  target_compile_definitions(compare_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(compare_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(compare_command_test trajsim)
  # check: exit codes and JUnit
  trajsim_add_test(check_command_test SOURCES check_command_test.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
  target_compile_definitions(check_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(check_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(check_command_test trajsim)
  # sweep: reads run.h5 back through trajsim::records
  trajsim_add_test(sweep_command_test SOURCES sweep_command_test.cpp LIBS trajsim::records LABEL cli)
  target_compile_definitions(sweep_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(sweep_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(sweep_command_test trajsim)
  # merge: shards of a sweep joined
  trajsim_add_test(merge_command_test SOURCES merge_command_test.cpp LABEL cli)
  target_compile_definitions(merge_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(merge_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(merge_command_test trajsim)
  # inspect: a model's report; a third-party arm fixed by it and run
  trajsim_add_test(inspect_command_test SOURCES inspect_command_test.cpp LIBS nlohmann_json::nlohmann_json LABEL cli)
  target_compile_definitions(inspect_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(inspect_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(inspect_command_test trajsim)
  # metrics: the column definitions, the same in --help and the docs
  trajsim_add_test(metrics_command_test SOURCES metrics_command_test.cpp LABEL cli)
  target_compile_definitions(metrics_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(metrics_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(metrics_command_test trajsim)
  # tune: the oscillator's known optimum, bad input
  trajsim_add_test(tune_command_test SOURCES tune_command_test.cpp LABEL cli)
  target_compile_definitions(tune_command_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(tune_command_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(tune_command_test trajsim)
  # SIGKILL in the middle of a run: no truncated file under a final name
  trajsim_add_test(kill_test SOURCES kill_test.cpp LABEL cli)
  target_compile_definitions(kill_test PRIVATE TRAJSIM_BIN="$<TARGET_FILE:trajsim>"
                             TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(kill_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_dependencies(kill_test trajsim)
endif()
