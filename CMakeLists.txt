cmake_minimum_required(VERSION 3.20)
project(InterceptSim VERSION 0.1.0 LANGUAGES C CXX)

# Release (-O2) unless told otherwise: benchmarks and campaigns want it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# No fused multiply-add contraction: the same source gives the same numbers on targets with FMA
# (aarch64, x86-64-v3) as on baseline x86-64 (conventions #7: portable results).
add_compile_options(-Wall -Wextra -ffp-contract=off)

# MPI scale-out of `interceptsim batch`: AUTO (default) builds it when MPI is found, ON requires
# MPI, OFF builds without it. cmake/Dependencies.cmake sets ISIM_MPI to the outcome.
set(ISIM_WITH_MPI AUTO CACHE STRING "MPI scale-out for batch campaigns: AUTO, ON or OFF")
set_property(CACHE ISIM_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
option(ISIM_BUILD_TESTS "Build the test suite" ON)
# The Python package (python/): a shared module linking the static (position-independent)
# libraries. Sanitizer and fuzz builds leave it out: an instrumented module cannot load into an
# uninstrumented python3.
option(ISIM_PYTHON "Build the interceptsim Python package (pybind11)" ON)
# libFuzzer targets (tests/fuzz/, clang only): every library is compiled with coverage
# instrumentation, ASan and UBSan so the fuzzers see and check the project's code. Build only the
# fuzz_* targets in such a build tree (tests/fuzz/run.sh).
option(ISIM_FUZZ "Build the libFuzzer targets (clang; instruments everything)" OFF)
if(ISIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ISIM_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT ISIM_BUILD_TESTS)
    message(FATAL_ERROR "ISIM_FUZZ needs ISIM_BUILD_TESTS=ON (the fuzz targets live in tests/fuzz/)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()
# Sanitizer build (cmake/Sanitizers.cmake; preset "asan"): "" (none) or e.g. "address,undefined".
set(ISIM_SANITIZE "" CACHE STRING "Sanitizers for every target: empty, or e.g. address,undefined")
if(ISIM_SANITIZE)
  if(ISIM_FUZZ)
    message(FATAL_ERROR "ISIM_SANITIZE and ISIM_FUZZ exclude each other (ISIM_FUZZ instruments with ASan and UBSan itself)")
  endif()
  include(cmake/Sanitizers.cmake)
endif()
if(ISIM_SANITIZE OR ISIM_FUZZ)
  set(ISIM_PYTHON OFF CACHE BOOL "" FORCE)
endif()

include(cmake/Dependencies.cmake)
include(cmake/RuntimeModules.cmake)
# Install layout (cmake/Install.cmake): GNU directories; the shipped data under
# ${CMAKE_INSTALL_DATADIR}/interceptsim (base/ compiles in where that is, see data_dir.hpp).
include(GNUInstallDirs)
set(ISIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/interceptsim)
set(ISIM_INSTALL_FULL_DATADIR ${CMAKE_INSTALL_FULL_DATADIR}/interceptsim)
# The run-time modules (isim/base/module_loader.hpp: LibTorch, MPI, OpenCV DNN), loaded only by
# the commands that need them: <build>/lib in the build tree, lib/interceptsim when installed.
set(ISIM_INSTALL_MODULEDIR ${CMAKE_INSTALL_LIBDIR}/interceptsim)
set(ISIM_INSTALL_FULL_MODULEDIR ${CMAKE_INSTALL_FULL_LIBDIR}/interceptsim)
# The Python packages (interceptsim, isim_rl, isim_detect, isim_reports), relative to the prefix:
# <prefix>/lib/python3.X/dist-packages, on Debian's python3 search path for the prefixes
# /usr/local and /usr; elsewhere add that folder to PYTHONPATH.
set(ISIM_INSTALL_PYTHONDIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python packages (relative to the prefix)")

# The floors, bottom up (arrows point down only; docs/architecture.md):
add_subdirectory(base)       # errors, archives, seeds and random numbers, atomic files, units
add_subdirectory(sim)        # plant, integrators, PX4-like controller, collision, runner
add_subdirectory(render)     # camera model, image kinematics, renderers, detector, sensors
add_subdirectory(policy)     # Policy interface, built-ins, plug-ins, the paper's method
add_subdirectory(scenarios)  # what a scenario file is: schema, loading, campaign distributions
add_subdirectory(flight)     # the closed loop of one run: sim + sensor + policy + observers
add_subdirectory(campaign)   # Monte-Carlo campaigns: threads, MPI, runs.csv, summary, videos
add_subdirectory(perception) # labelled image datasets, detector evaluation by distance band
add_subdirectory(cli)        # the interceptsim command (thin)
add_subdirectory(reports)    # Python: figures and the HTML report from result files
if(ISIM_PYTHON)
  add_subdirectory(python)   # the interceptsim Python package (pybind11): runs, campaigns, RL envs
  add_subdirectory(learning) # isim_rl's native PPO kernels (the Python packages: cmake/Venv.cmake)
endif()
# <build>/venv: the Python packages installed from their pyproject.toml; the tests run its python.
include(cmake/Venv.cmake)
# The run-time modules (isim_torch, isim_onnx, isim_mpi): built with everything that may load them.
get_property(ISIM_MODULES GLOBAL PROPERTY ISIM_MODULES)
add_custom_target(isim_modules DEPENDS ${ISIM_MODULES})
add_dependencies(interceptsim isim_modules)
if(TARGET isim_python_core)
  add_dependencies(isim_python_core isim_modules)
endif()
if(ISIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The link closure of every library, for the layering test (tests/base/link_deps_test.cmake).
include(cmake/LinkClosure.cmake)
isim_write_link_closure(${CMAKE_BINARY_DIR}/link_closure
  isim_base isim_control isim_sim isim_image_kinematics isim_render isim_nn
  isim_method isim_policy isim_scenarios isim_flight isim_campaign
  isim_perception ${ISIM_MODULES})
# cmake --install: the CLI, the libraries, their headers, the shipped data, the CMake package.
include(cmake/Install.cmake)
if(ISIM_SANITIZE)  # link tests/support/keep_libraries_loaded.c into every executable
  isim_sanitize_executables(${PROJECT_SOURCE_DIR})
endif()
