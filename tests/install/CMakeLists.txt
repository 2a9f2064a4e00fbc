# InterceptSim as a dependency (cmake/Install.cmake): install into a scratch prefix, build a
# plug-in and a C++ program as outside projects against it, fly with the installed CLI.
add_test(NAME install.OutsideProjectsBuildAndFlyAgainstTheInstall
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work "-DGENERATOR=${CMAKE_GENERATOR}"
          -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DC_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER} -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -DPYTHON_DIR=${ISIM_INSTALL_PYTHONDIR} -DWITH_INTERCEPTSIM=${ISIM_PYTHON}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.OutsideProjectsBuildAndFlyAgainstTheInstall PROPERTIES
  LABELS integration TIMEOUT 300)
