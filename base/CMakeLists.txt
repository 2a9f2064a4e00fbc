# base/: the floor below everything: the three error tiers, config Bounds and the YAML/JSON
# archives, seeds and portable random numbers, exact number formatting, atomic file output (and
# its test-only fault points), units. No physics, no GL, no CVODE.
add_library(isim_base
  src/atomic_file.cpp
  src/fault_point.cpp
  src/format.cpp
  src/random.cpp
  src/serialize.cpp
  src/yaml_archive.cpp)
target_include_directories(isim_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_base PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
