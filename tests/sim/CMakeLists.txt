add_executable(test_sim plant_test.cpp integrator_test.cpp runner_test.cpp collision_world_test.cpp environment_test.cpp)
target_link_libraries(test_sim PRIVATE isim_sim GTest::gtest_main)
gtest_discover_tests(test_sim PROPERTIES LABELS unit)
