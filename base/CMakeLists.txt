# base/: the floor below everything: the three error tiers, config Bounds and the YAML/JSON
# archives, seeds and portable random numbers, exact number formatting, atomic file output (and
# its test-only fault points), units, where the shipped data lives. No physics, no GL, no CVODE.
add_library(isim_base
  src/atomic_file.cpp
  src/data_dir.cpp
  src/fault_point.cpp
  src/format.cpp
  src/module_loader.cpp
  src/object_paths.cpp
  src/progress_line.cpp
  src/random.cpp
  src/serialize.cpp
  src/nearest_key.cpp
  src/yaml_archive.cpp)
target_include_directories(isim_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_base PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS})
# DataDir() (data_dir.hpp): the source tree, the installed data folder and the way from the
# installed executables to it (relative, so a moved prefix still works; see cmake/Install.cmake).
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  set(_isim_data_from_bin ${ISIM_INSTALL_FULL_DATADIR})
else()
  file(RELATIVE_PATH _isim_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${ISIM_INSTALL_FULL_DATADIR})
endif()
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "ISIM_BUILD_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";ISIM_INSTALL_DATA_DIR=\"${ISIM_INSTALL_FULL_DATADIR}\";ISIM_DATA_DIR_FROM_BINDIR=\"${_isim_data_from_bin}\"")
# ModuleCandidates() (module_loader.hpp): the build tree's module folder, the configured install
# module folder and the ways to it from the installed executables and from the installed Python
# package (relative, so a moved prefix still works).
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(_isim_modules_from_bin ${ISIM_INSTALL_FULL_MODULEDIR})
  set(_isim_modules_from_python ${ISIM_INSTALL_FULL_MODULEDIR})
else()
  file(RELATIVE_PATH _isim_modules_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${ISIM_INSTALL_FULL_MODULEDIR})
  file(RELATIVE_PATH _isim_modules_from_python ${CMAKE_INSTALL_PREFIX}/${ISIM_INSTALL_PYTHONDIR}/interceptsim
       ${ISIM_INSTALL_FULL_MODULEDIR})
endif()
set_source_files_properties(src/module_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  "ISIM_BUILD_MODULE_DIR=\"${CMAKE_LIBRARY_OUTPUT_DIRECTORY}\";ISIM_INSTALL_MODULE_DIR=\"${ISIM_INSTALL_FULL_MODULEDIR}\";ISIM_MODULE_DIR_FROM_BINDIR=\"${_isim_modules_from_bin}\";ISIM_MODULE_DIR_FROM_PYTHONDIR=\"${_isim_modules_from_python}\"")
