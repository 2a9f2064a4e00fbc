# python/: the `interceptsim` Python package (pybind11): scenario files, runs and campaigns,
# policy files, and the Gymnasium-style RL environments (InterceptEnv, VectorInterceptEnv).
# Assembled into <build>/python/ (pyproject.toml, interceptsim/ with the _core module), a project
# pip installs: cmake/Venv.cmake installs it into <build>/venv (build/venv/bin/python -c "import
# interceptsim"); `cmake --install` puts the package into <prefix>/${ISIM_INSTALL_PYTHONDIR}.
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(isim_python_core MODULE NO_EXTRAS
  src/module.cpp
  src/env_core.cpp
  src/vector_core.cpp
  src/lyapunov_problem.cpp
  src/to_python.cpp)
target_link_libraries(isim_python_core PRIVATE isim_campaign isim_flight isim_method)
set(ISIM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/interceptsim)
set_target_properties(isim_python_core PROPERTIES
  OUTPUT_NAME _core
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${ISIM_PYTHON_PACKAGE_DIR})

# The pure-Python part, copied beside the module at build time (edits take effect on rebuild).
set(ISIM_PYTHON_SOURCES __init__.py spaces.py gym_compat.py env.py bench.py)
foreach(f ${ISIM_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${ISIM_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/interceptsim/${f}
            ${ISIM_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/interceptsim/${f})
  list(APPEND ISIM_PYTHON_COPIES ${ISIM_PYTHON_PACKAGE_DIR}/${f})
endforeach()
# pyproject.toml beside the package: <build>/python/ is the installable project.
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/pyproject.toml
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml
          ${CMAKE_BINARY_DIR}/python/pyproject.toml
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml)
list(APPEND ISIM_PYTHON_COPIES ${CMAKE_BINARY_DIR}/python/pyproject.toml)
add_custom_target(isim_python ALL DEPENDS ${ISIM_PYTHON_COPIES} isim_python_core)
# What the venv's install of <build>/python/ depends on (cmake/Venv.cmake).
set(ISIM_PYTHON_PROJECT_FILES ${ISIM_PYTHON_COPIES} isim_python_core PARENT_SCOPE)

# Installed as <prefix>/${ISIM_INSTALL_PYTHONDIR}/interceptsim (top-level CMakeLists.txt).
install(TARGETS isim_python_core LIBRARY DESTINATION ${ISIM_INSTALL_PYTHONDIR}/interceptsim)
list(TRANSFORM ISIM_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/interceptsim/ OUTPUT_VARIABLE _py)
install(FILES ${_py} DESTINATION ${ISIM_INSTALL_PYTHONDIR}/interceptsim)
