add_executable(test_policy_builtin builtin_policy_test.cpp)
target_link_libraries(test_policy_builtin PRIVATE isim_policy GTest::gtest_main)
target_compile_definitions(test_policy_builtin PRIVATE ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_policy_builtin PROPERTIES LABELS unit)

# Closed loop with the oracle sensor: every built-in policy intercepts the paper's balloon.
add_executable(test_policy_closed_loop closed_loop_test.cpp)
target_link_libraries(test_policy_closed_loop PRIVATE isim_flight GTest::gtest_main)
gtest_discover_tests(test_policy_closed_loop PROPERTIES LABELS integration)
