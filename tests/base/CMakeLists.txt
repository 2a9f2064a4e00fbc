# base/: the YAML and JSON archives (and, through them, the Bounds every config uses), and the
# portable random distributions.
add_executable(test_base archive_test.cpp random_test.cpp)
target_link_libraries(test_base PRIVATE isim_base GTest::gtest_main)
gtest_discover_tests(test_base PROPERTIES LABELS unit)

# Layering: render/ and policy/ link neither CVODE nor Bullet (from CMake's target properties).
add_test(NAME base.LinkLayering
  COMMAND ${CMAKE_COMMAND} -DCLOSURE=${CMAKE_BINARY_DIR}/link_closure -P ${CMAKE_CURRENT_SOURCE_DIR}/link_deps_test.cmake)
set_tests_properties(base.LinkLayering PROPERTIES LABELS unit)
