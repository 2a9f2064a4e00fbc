# sim/: the world, no I/O. Plant, integrators, the multi-rate runner, wind and target motion,
# Bullet collision; the PX4-like controller in control/.
add_subdirectory(control)
add_library(isim_sim
  src/collision_world.cpp
  src/environment.cpp
  src/integrator.cpp
  src/integrator_cvode.cpp
  src/integrator_rk4.cpp
  src/plant.cpp
  src/runner.cpp
  src/scripted_commands.cpp
  src/termination.cpp)
target_include_directories(isim_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(isim_sim
  PUBLIC isim_base isim_control Eigen3::Eigen
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared PkgConfig::BULLET64)
