# Regression tests on interception success rate (label: regression): seeded campaigns of the
# shipped paper scenario (oracle sensor) for the paper's policy and the baselines, a reduced
# offset sweep, 10 runs with the rendered camera and the detector in the loop, and 10 runs each
# with the learned (ONNX) detector, without and with the camera effects, and the perception
# benchmark (its oracle flies, the HSV detector fails).
add_executable(test_regression success_rate_test.cpp)
target_link_libraries(test_regression PRIVATE isim_campaign GTest::gtest_main)
gtest_discover_tests(test_regression PROPERTIES LABELS regression TIMEOUT 600)
