# sim/: the world, no I/O. Plant, integrators, closed-loop runner, metrics.
add_subdirectory(control)
file(GLOB ISIM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(isim_sim ${ISIM_SIM_SOURCES})
target_include_directories(isim_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_sim
  PUBLIC Eigen3::Eigen isim_control
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared PkgConfig::BULLET64)
