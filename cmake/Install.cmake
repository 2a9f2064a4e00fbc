# `cmake --install BUILD [--prefix P]`: the CLI, the libraries and their public headers, the
# shipped data, and the CMake package InterceptSim (docs/library.md).
# Included at the end of the top-level CMakeLists.txt, when every target exists.
#
#   bin/interceptsim
#   lib/interceptsim/libisim_*.so             the run-time modules (torch, onnx, gl, media, mpi)
#   lib/libisim_*.a                          the libraries (static, as built)
#   include/isim/...                         every library's include/ tree, plugin_abi.h included
#   lib/cmake/InterceptSim/                  InterceptSimConfig.cmake, ...ConfigVersion.cmake and
#                                            the exported targets (namespace InterceptSim::)
#   ${ISIM_INSTALL_PYTHONDIR}/               the Python packages interceptsim (python/CMakeLists.txt),
#                                            isim_rl, isim_detect, isim_reports
#   share/interceptsim/                      isim::DataDir() of the installed CLI (base/data_dir.hpp),
#                                            in the source tree's layout, so that the shipped
#                                            scenarios' relative names still resolve:
#     scenarios/*.yaml, scenarios/vehicles/    the shipped scenarios and the vehicle file
#     policy/networks/, policy/configs/        the shipped network and its training config
#     policy/examples/example_plugin.c         the example plug-in's source
#     reports/isim_reports/                    the copy of isim_reports that `verify`, `particle`
#                                              and `report` run (PYTHONPATH set by the CLI,
#                                              cli/reports_plot.cpp)
include(CMakePackageConfigHelpers)

# The C++ libraries, bottom up. Static as built (no BUILD_SHARED_LIBS), so the export carries
# their private dependencies as $<LINK_ONLY:...> and InterceptSimConfig.cmake finds them all.
set(ISIM_EXPORTED_LIBRARIES
  isim_base isim_control isim_sim isim_image_kinematics isim_render isim_nn
  isim_method isim_policy isim_scenarios isim_flight
  isim_campaign isim_perception)
set(ISIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/InterceptSim)

# The names an outside project sees, also inside this build (add_subdirectory users, and the
# same spelling everywhere): InterceptSim::isim_base ... and InterceptSim::plugin_abi.
foreach(t ${ISIM_EXPORTED_LIBRARIES})
  add_library(InterceptSim::${t} ALIAS ${t})
endforeach()
add_library(InterceptSim::plugin_abi ALIAS isim_plugin_abi)

# A sanitizer build's libraries need the sanitizer runtime wherever they are linked.
if(ISIM_SANITIZE)
  target_link_options(isim_base INTERFACE "$<INSTALL_INTERFACE:${ISIM_SANITIZE_FLAGS}>")
endif()

install(TARGETS interceptsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The run-time modules (isim/base/module_loader.hpp), where the installed executables, the
# installed Python package and outside programs on the installed libraries look for them.
install(TARGETS ${ISIM_MODULES} LIBRARY DESTINATION ${ISIM_INSTALL_MODULEDIR})
install(TARGETS ${ISIM_EXPORTED_LIBRARIES} EXPORT InterceptSimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS isim_plugin_abi EXPORT InterceptSimPluginAbiTargets
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir base sim/control sim render policy scenarios flight campaign perception)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()

install(EXPORT InterceptSimTargets NAMESPACE InterceptSim:: DESTINATION ${ISIM_INSTALL_CMAKEDIR})
install(EXPORT InterceptSimPluginAbiTargets NAMESPACE InterceptSim:: DESTINATION ${ISIM_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/InterceptSimConfig.cmake.in
  ${CMAKE_BINARY_DIR}/InterceptSimConfig.cmake
  INSTALL_DESTINATION ${ISIM_INSTALL_CMAKEDIR}
  PATH_VARS ISIM_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/InterceptSimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/InterceptSimConfig.cmake ${CMAKE_BINARY_DIR}/InterceptSimConfigVersion.cmake
  DESTINATION ${ISIM_INSTALL_CMAKEDIR})

# The shipped data, in the source tree's layout under ISIM_INSTALL_DATADIR.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${ISIM_INSTALL_DATADIR}/scenarios
  FILES_MATCHING PATTERN "*.yaml" PATTERN "include" EXCLUDE PATTERN "src" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/policy/networks ${PROJECT_SOURCE_DIR}/policy/configs
                  ${PROJECT_SOURCE_DIR}/policy/examples
  DESTINATION ${ISIM_INSTALL_DATADIR}/policy)
# The shipped balloon detector (render/models: the ONNX file and its training record).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/render/models DESTINATION ${ISIM_INSTALL_DATADIR}/render)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/reports/isim_reports DESTINATION ${ISIM_INSTALL_DATADIR}/reports
  PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
# The pure-Python packages, beside interceptsim in ISIM_INSTALL_PYTHONDIR (top-level CMakeLists.txt),
# and isim_rl's native kernels (learning/CMakeLists.txt).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/learning/rl/isim_rl ${PROJECT_SOURCE_DIR}/learning/detect/isim_detect
                  ${PROJECT_SOURCE_DIR}/reports/isim_reports
  DESTINATION ${ISIM_INSTALL_PYTHONDIR} PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
if(TARGET isim_rl_native)
  install(TARGETS isim_rl_native LIBRARY DESTINATION ${ISIM_INSTALL_PYTHONDIR}/isim_rl)
endif()
