add_executable(test_control px4_cascade_test.cpp px4_closed_loop_test.cpp)
target_link_libraries(test_control PRIVATE isim_control GTest::gtest_main)
gtest_discover_tests(test_control PROPERTIES LABELS unit)
