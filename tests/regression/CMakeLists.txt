# Regression tests on interception success rate (label: regression): seeded campaigns of the
# shipped paper scenario with the oracle sensor, for the paper's policy and the baselines.
add_executable(test_regression success_rate_test.cpp)
target_link_libraries(test_regression PRIVATE isim_scenarios GTest::gtest_main)
gtest_discover_tests(test_regression PROPERTIES LABELS regression TIMEOUT 600)
