# A policy plug-in built outside InterceptSim against an installed copy of it: the C ABI header
# through InterceptSim::plugin_abi and nothing else (COMPONENTS plugin_abi finds no other
# package). Configure with -DCMAKE_PREFIX_PATH=<prefix> -DPLUGIN_SOURCE=<a plug-in .c file>.
cmake_minimum_required(VERSION 3.20)
project(outside_plugin LANGUAGES C)
find_package(InterceptSim REQUIRED COMPONENTS plugin_abi)
if(NOT PLUGIN_SOURCE)
  message(FATAL_ERROR "set PLUGIN_SOURCE to the plug-in's C file")
endif()
add_library(outside_plugin MODULE ${PLUGIN_SOURCE})
target_link_libraries(outside_plugin PRIVATE InterceptSim::plugin_abi m)
set_target_properties(outside_plugin PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
