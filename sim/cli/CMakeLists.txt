# the trajsim executable: thin, only parses and calls the libraries
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(trajsim
  main.cpp
  cli_util.cpp
  plan_command.cpp
  ik_command.cpp
)
set_target_properties(trajsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(trajsim PRIVATE trajsim::planners trajsim::io CLI11::CLI11 nlohmann_json::nlohmann_json)
# CLI11 and nlohmann/json (~5 s of parsing each) once for the executable's sources
target_precompile_headers(trajsim PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
# the simulation commands exist when the simulation library is built
if(TARGET trajsim_sim)
  target_sources(trajsim PRIVATE run_command.cpp compare_command.cpp check_command.cpp render_flags.cpp sweep_command.cpp
    merge_command.cpp map_command.cpp tune_command.cpp)
  target_link_libraries(trajsim PRIVATE trajsim::sim)
  target_compile_definitions(trajsim PRIVATE TRAJSIM_HAVE_SIM=1)
endif()
install(TARGETS trajsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
