# The PX4-like velocity -> attitude -> rate -> allocation cascade: a pure library.
file(GLOB ISIM_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(isim_control ${ISIM_CONTROL_SOURCES})
target_include_directories(isim_control PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(isim_control PUBLIC Eigen3::Eigen)
