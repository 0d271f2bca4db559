# trajsim::sim — MuJoCo, urdfdom, assimp, OSMesa, HDF5 — and the trajsim executable.
if(TRAJSIM_BUILD_SIM)
  include(sim_library.cmake)
endif()
if(NOT TRAJSIM_FUZZ OR TRAJSIM_SANITIZE)  # a fuzzing build alone makes the fuzz targets only
  add_subdirectory(cli)
endif()
