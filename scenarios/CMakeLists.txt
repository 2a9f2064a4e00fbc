# scenarios/: YAML loading and validation, Monte-Carlo sampling, batch runner, and the CLI.
file(GLOB ISIM_SCENARIOS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT ISIM_MPI)
  list(FILTER ISIM_SCENARIOS_SOURCES EXCLUDE REGEX "/batch_mpi\\.cpp$")
endif()
add_library(isim_scenarios ${ISIM_SCENARIOS_SOURCES})
target_include_directories(isim_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_scenarios PUBLIC isim_sim isim_control isim_render isim_policy isim_policy_plugin isim_policy_torch yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(isim_scenarios PUBLIC
  ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The batch runner's MPI transport (src/batch_mpi.cpp); only the library sees mpi.h.
if(ISIM_MPI)
  target_link_libraries(isim_scenarios PRIVATE MPI::MPI_C)
  target_compile_definitions(isim_scenarios PRIVATE ISIM_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()

# The CLI: every src/cli/cmd_*.cpp registers one subcommand.
file(GLOB ISIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(interceptsim ${ISIM_CLI_SOURCES})
target_link_libraries(interceptsim PRIVATE isim_scenarios CLI11::CLI11)
# Libraries the CLI subcommands call into (render/, policy/) are linked when they exist.
foreach(lib isim_render isim_policy isim_method isim_nn)
  if(TARGET ${lib})
    target_link_libraries(interceptsim PRIVATE ${lib})
  endif()
endforeach()
