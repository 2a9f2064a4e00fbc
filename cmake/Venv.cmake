# The build tree's Python environment, <build>/venv: Debian's /usr/bin/python3 with its packages
# (--system-site-packages: numpy, torch, pytest, ...) and the project's four packages installed
# from their pyproject.toml by Debian's pip (--without-pip: no ensurepip), offline:
#   pip install --no-deps --no-build-isolation --no-index PROJECT...
# The ALL build (target isim_venv) makes it again whenever a package's files or pyproject.toml
# change. Every Python test runs its python (ISIM_VENV_RUN); so can anyone, e.g.
#   build/venv/bin/python -m isim_rl train ...
# Included by the top-level CMakeLists.txt after python/ (the interceptsim project in
# <build>/python, when ISIM_PYTHON).
set(ISIM_VENV ${CMAKE_BINARY_DIR}/venv)
set(ISIM_VENV_PYTHON ${ISIM_VENV}/bin/python)
# How tests run it: without an inherited PYTHONPATH or the user's site-packages, so that they
# find the project's code through the venv only.
set(ISIM_VENV_RUN ${CMAKE_COMMAND} -E env --unset=PYTHONPATH PYTHONNOUSERSITE=1 ${ISIM_VENV_PYTHON})

# pip, setuptools (the build backend) and wheel (its bdist_wheel) come from Debian (looked up,
# not imported: importing pip before setuptools trips setuptools' distutils check).
execute_process(COMMAND /usr/bin/python3 -c
                  "import importlib.util as u; print(' '.join(m for m in ('pip', 'setuptools', 'wheel') if not u.find_spec(m)))"
                OUTPUT_VARIABLE _missing OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _missing STREQUAL "")
  message(FATAL_ERROR "<build>/venv: /usr/bin/python3 has no ${_missing}; "
                      "apt-get install python3-pip python3-setuptools python3-wheel")
endif()

# isim_venv_project(DIR PACKAGE SOURCE SRC [COPY] [EXTRA file...]): a project to install, DIR
# holding pyproject.toml and the package folder PACKAGE, whose sources are in SRC (its
# pyproject.toml must carry PROJECT_VERSION). COPY: DIR is made at build time as a copy of
# SRC/pyproject.toml and SRC/PACKAGE (without __pycache__), so that pip's in-tree build
# (DIR/build, DIR/*.egg-info) writes nothing into the source tree; EXTRA files (built ones, e.g.
# a native module) are copied into DIR/PACKAGE after it.
set(ISIM_VENV_PROJECTS "")
set(ISIM_VENV_DEPENDS "")
function(isim_venv_project dir package)
  cmake_parse_arguments(PARSE_ARGV 2 arg "COPY" "SOURCE" "EXTRA")
  file(STRINGS ${arg_SOURCE}/pyproject.toml version REGEX "^version = ")
  if(NOT version MATCHES "^version = \"${PROJECT_VERSION}\"")
    message(FATAL_ERROR "${arg_SOURCE}/pyproject.toml: '${version}', expected version = \"${PROJECT_VERSION}\"")
  endif()
  if(arg_COPY)
    set(copy_extra "")
    if(arg_EXTRA)
      set(copy_extra COMMAND ${CMAKE_COMMAND} -E copy_if_different ${arg_EXTRA} ${dir}/${package})
    endif()
    file(GLOB_RECURSE files CONFIGURE_DEPENDS ${arg_SOURCE}/${package}/*)
    list(FILTER files EXCLUDE REGEX "/__pycache__/")
    # The file list, rewritten only when it changes: a removed file makes the copy again too.
    list(JOIN files "\n" listing)
    file(CONFIGURE OUTPUT ${dir}.files CONTENT "${listing}\n" @ONLY)
    add_custom_command(OUTPUT ${dir}/pyproject.toml
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${dir}
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${arg_SOURCE}/${package} ${dir}/${package}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${dir}/${package}/__pycache__
      COMMAND ${CMAKE_COMMAND} -E copy ${arg_SOURCE}/pyproject.toml ${dir}/pyproject.toml
      ${copy_extra}
      DEPENDS ${arg_SOURCE}/pyproject.toml ${files} ${dir}.files ${arg_EXTRA}
      COMMENT "Copying the Python project ${package} into ${dir}")
    set(ISIM_VENV_DEPENDS ${ISIM_VENV_DEPENDS} ${dir}/pyproject.toml PARENT_SCOPE)
  endif()
  set(ISIM_VENV_PROJECTS ${ISIM_VENV_PROJECTS} "${dir}:${package}" PARENT_SCOPE)
endfunction()

if(ISIM_PYTHON)
  # <build>/python: python/CMakeLists.txt assembles it (pyproject.toml, interceptsim/, _core).
  isim_venv_project(${CMAKE_BINARY_DIR}/python interceptsim SOURCE ${PROJECT_SOURCE_DIR}/python)
  list(APPEND ISIM_VENV_DEPENDS ${ISIM_PYTHON_PROJECT_FILES})
endif()
foreach(p learning/rl:isim_rl learning/detect:isim_detect reports:isim_reports)
  string(REPLACE ":" ";" p ${p})
  list(GET p 0 src)
  list(GET p 1 package)
  set(extra "")
  if(package STREQUAL "isim_rl" AND TARGET isim_rl_native)
    set(extra EXTRA $<TARGET_FILE:isim_rl_native>)  # learning/CMakeLists.txt
  endif()
  isim_venv_project(${CMAKE_BINARY_DIR}/python-projects/${package} ${package}
                    SOURCE ${PROJECT_SOURCE_DIR}/${src} COPY ${extra})
endforeach()

# A fresh venv each time (no package left from before), then one pip run for every project (no
# pip configuration file read); setuptools' leftovers of the previous run (build/, *.egg-info)
# are removed first.
set(_clean "")
set(_dirs "")
foreach(p ${ISIM_VENV_PROJECTS})
  string(REPLACE ":" ";" p ${p})
  list(GET p 0 dir)
  list(GET p 1 package)
  list(APPEND _clean ${dir}/build ${dir}/${package}.egg-info)
  list(APPEND _dirs ${dir})
endforeach()
add_custom_command(OUTPUT ${ISIM_VENV}/installed.stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_clean}
  COMMAND /usr/bin/python3 -m venv --clear --system-site-packages --without-pip ${ISIM_VENV}
  COMMAND ${CMAKE_COMMAND} -E env --unset=PYTHONPATH PYTHONNOUSERSITE=1 PIP_CONFIG_FILE=/dev/null
          ${ISIM_VENV_PYTHON} -m pip install -q --no-deps --no-build-isolation --no-index --no-cache-dir
          --disable-pip-version-check ${_dirs}
  COMMAND ${CMAKE_COMMAND} -E touch ${ISIM_VENV}/installed.stamp
  DEPENDS ${ISIM_VENV_DEPENDS}
  COMMENT "Installing the Python packages into ${ISIM_VENV}")
add_custom_target(isim_venv ALL DEPENDS ${ISIM_VENV}/installed.stamp)
if(TARGET isim_python)
  add_dependencies(isim_venv isim_python)
endif()
