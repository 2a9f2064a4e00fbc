# Tests of the policy plug-ins (policy/CMakeLists.txt: isim_policy's loaders, the isim_torch module).
#   test_policy_plugins      - shared-library plug-ins: example plug-in actions, loader errors.
#                              No LibTorch.
#   test_policy_torchscript  - TorchScript policies, cross-checked against the example plug-in.
#   bench_policy_plugins     - Google Benchmark of the per-call cost (not a ctest test).

# Broken and probing plug-ins the loader tests load.
add_library(isim_test_plugin_wrong_version MODULE bad_plugins.c)
target_compile_definitions(isim_test_plugin_wrong_version PRIVATE ISIM_TEST_WRONG_VERSION)
add_library(isim_test_plugin_missing_act MODULE bad_plugins.c)
target_compile_definitions(isim_test_plugin_missing_act PRIVATE ISIM_TEST_MISSING_ACT)
add_library(isim_test_plugin_probe MODULE probe_plugin.cpp)
set(_isim_test_plugins isim_test_plugin_wrong_version isim_test_plugin_missing_act
                       isim_test_plugin_probe)
foreach(t ${_isim_test_plugins})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/policy/include)
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

set(_isim_plugin_defs
  ISIM_EXAMPLE_PLUGIN="$<TARGET_FILE:isim_example_plugin>"
  ISIM_WRONG_VERSION_PLUGIN="$<TARGET_FILE:isim_test_plugin_wrong_version>"
  ISIM_MISSING_ACT_PLUGIN="$<TARGET_FILE:isim_test_plugin_missing_act>"
  ISIM_PROBE_PLUGIN="$<TARGET_FILE:isim_test_plugin_probe>")

add_executable(test_policy_plugins plugin_test.cpp)
target_link_libraries(test_policy_plugins PRIVATE isim_policy GTest::gtest_main)
target_compile_definitions(test_policy_plugins PRIVATE ${_isim_plugin_defs})
add_dependencies(test_policy_plugins isim_example_plugin ${_isim_test_plugins})
gtest_discover_tests(test_policy_plugins PROPERTIES LABELS unit)

add_executable(test_policy_torchscript torchscript_test.cpp)
target_link_libraries(test_policy_torchscript PRIVATE isim_policy torch
                                                      GTest::gtest_main)
get_target_property(_isim_torch_inc torch INTERFACE_INCLUDE_DIRECTORIES)
if(_isim_torch_inc)
  target_include_directories(test_policy_torchscript SYSTEM PRIVATE ${_isim_torch_inc})
endif()
target_compile_definitions(test_policy_torchscript PRIVATE ${_isim_plugin_defs})
add_dependencies(test_policy_torchscript isim_example_plugin)
gtest_discover_tests(test_policy_torchscript DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Benchmark (not registered with ctest): bin/bench_policy_plugins.
if(TARGET benchmark::benchmark)
  add_executable(bench_policy_plugins bench_plugins.cpp)
  target_link_libraries(bench_policy_plugins PRIVATE isim_policy torch
                                                     benchmark::benchmark)
  if(_isim_torch_inc)
    target_include_directories(bench_policy_plugins SYSTEM PRIVATE ${_isim_torch_inc})
  endif()
  target_compile_definitions(bench_policy_plugins PRIVATE ${_isim_plugin_defs})
  add_dependencies(bench_policy_plugins isim_example_plugin)
endif()

# Acceptance: the example .so and a TorchScript module fly paper_balloon_15ms through the
# plug-in path of the scenario.
add_executable(test_policy_plugin_flight plugin_flight_test.cpp)
target_link_libraries(test_policy_plugin_flight PRIVATE isim_flight torch GTest::gtest_main)
if(_isim_torch_inc)
  target_include_directories(test_policy_plugin_flight SYSTEM PRIVATE ${_isim_torch_inc})
endif()
target_compile_definitions(test_policy_plugin_flight PRIVATE ${_isim_plugin_defs})
add_dependencies(test_policy_plugin_flight isim_example_plugin ${_isim_test_plugins})
gtest_discover_tests(test_policy_plugin_flight PROPERTIES LABELS integration)
