# The scenario schema, loading and resolution. Test data (scenario files, good and bad) in data/,
# shared with the flight/, campaign/ and cli/ tests.
add_executable(test_scenarios scenario_test.cpp)
target_link_libraries(test_scenarios PRIVATE isim_scenarios GTest::gtest_main)
target_compile_definitions(test_scenarios PRIVATE ISIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_scenarios PROPERTIES LABELS unit)
