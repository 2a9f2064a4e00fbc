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
add_compile_options(-Wall -Wextra)

# MPI scale-out of `interceptsim batch`: AUTO (default) builds it when MPI is found, ON requires
# MPI, OFF builds without it. cmake/Dependencies.cmake sets ISIM_MPI to the outcome.
set(ISIM_WITH_MPI AUTO CACHE STRING "MPI scale-out for batch campaigns: AUTO, ON or OFF")
set_property(CACHE ISIM_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
option(ISIM_BUILD_TESTS "Build the test suite" ON)

include(cmake/Dependencies.cmake)

add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(policy)
add_subdirectory(scenarios)
add_subdirectory(reports)
if(ISIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
