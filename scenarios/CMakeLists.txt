# scenarios/: what a scenario file is: the schema (config structs of sim/, render/, policy/),
# YAML loading with file:line:key errors, resolution of defaults, the campaign section's
# distributions and each run's sampled scenario. The shipped scenario files live beside it.
add_library(isim_scenarios
  src/campaign_spec.cpp
  src/dataset_config.cpp
  src/scenario.cpp
  src/scenario_file.cpp)
target_include_directories(isim_scenarios PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_scenarios PUBLIC isim_base isim_sim isim_control isim_render isim_policy
  yaml-cpp)
# The tests find the source tree's files through ISIM_SOURCE_DIR (build tree only: the installed
# libraries find the shipped data through isim::DataDir()).
target_compile_definitions(isim_scenarios PUBLIC $<BUILD_INTERFACE:ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}">)
