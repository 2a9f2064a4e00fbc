# The PX4-like velocity -> attitude -> rate -> allocation cascade: a pure library on base/ only.
add_library(isim_control
  src/control_math.cpp
  src/mixer_quad_x.cpp
  src/px4_cascade.cpp)
target_include_directories(isim_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_control PUBLIC isim_base Eigen3::Eigen)
