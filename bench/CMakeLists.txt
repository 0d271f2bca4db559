# Google Benchmark targets: timings live here, never in pass/fail tests.
find_package(benchmark REQUIRED)

add_executable(planners_bench planners_bench.cpp)
target_link_libraries(planners_bench PRIVATE trajsim::planners benchmark::benchmark)

if(TARGET trajsim_sim)
  add_executable(sim_bench sim_bench.cpp)
  target_link_libraries(sim_bench PRIVATE trajsim::physics trajsim::records benchmark::benchmark)
  target_compile_definitions(sim_bench PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# rendering throughput: trajsim's Renderer vs a bare mjr_render + mjr_readPixels loop
if(TARGET trajsim_sim)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE trajsim::render PkgConfig::OSMESA benchmark::benchmark)
  target_compile_definitions(render_bench PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# long-run memory: a 10-minute simulated run through run_scenario, peak RSS (not a Google Benchmark)
if(TARGET trajsim_sim)
  add_executable(long_run long_run.cpp)
  target_link_libraries(long_run PRIVATE trajsim::campaign)
  target_compile_definitions(long_run PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# the Omega look's throughput: bare loop, one process, 1..3 worker processes (not a Google Benchmark)
if(TARGET trajsim_sim)
  add_executable(render_scaling render_scaling.cpp)
  target_link_libraries(render_scaling PRIVATE trajsim::render PkgConfig::OSMESA)
  target_compile_definitions(render_scaling PRIVATE TRAJSIM_DEFAULT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
