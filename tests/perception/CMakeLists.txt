# interceptsim dataset and detection: labels against the rendered balloon, the folder, bad
# input; the detection figures.
add_executable(test_dataset dataset_test.cpp detection_eval_test.cpp)
target_link_libraries(test_dataset PRIVATE isim_perception GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_dataset PRIVATE ISIM_CLI="$<TARGET_FILE:interceptsim>")
add_dependencies(test_dataset interceptsim)
gtest_discover_tests(test_dataset PROPERTIES LABELS integration)
