add_executable(test_scenarios yaml_archive_test.cpp scenario_test.cpp)
target_link_libraries(test_scenarios PRIVATE isim_scenarios GTest::gtest_main)
target_compile_definitions(test_scenarios PRIVATE ISIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_scenarios PROPERTIES LABELS unit)

# Closed loop on the shipped velocity_step scenario and the CLI end to end.
add_executable(test_cli cli_test.cpp velocity_step_test.cpp camera_loop_test.cpp campaign_test.cpp)
target_link_libraries(test_cli PRIVATE isim_scenarios GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE
  ISIM_CLI="$<TARGET_FILE:interceptsim>" ISIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(test_cli interceptsim)
gtest_discover_tests(test_cli PROPERTIES LABELS integration)

# Every shipped scenario is also a short smoke test (conventions #12).
file(GLOB ISIM_SHIPPED_SCENARIOS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(scn ${ISIM_SHIPPED_SCENARIOS})
  get_filename_component(name ${scn} NAME_WE)
  add_test(NAME smoke_${name}
    COMMAND interceptsim fly ${scn} --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_${name})
  set_tests_properties(smoke_${name} PROPERTIES LABELS smoke TIMEOUT 120)
endforeach()
