# flight/: the closed loop of one run.
add_executable(test_flight intercept_observer_test.cpp run_metrics_test.cpp policy_trace_test.cpp)
target_link_libraries(test_flight PRIVATE isim_flight GTest::gtest_main)
target_compile_definitions(test_flight PRIVATE ISIM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/scenarios/data")
gtest_discover_tests(test_flight PROPERTIES LABELS unit)

# The velocity_step closed loop and the camera in the loop, on the shipped scenarios.
add_executable(test_flight_loop velocity_step_test.cpp camera_loop_test.cpp)
target_link_libraries(test_flight_loop PRIVATE isim_flight GTest::gtest_main)
target_compile_definitions(test_flight_loop PRIVATE ISIM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/scenarios/data")
gtest_discover_tests(test_flight_loop PROPERTIES LABELS integration)
