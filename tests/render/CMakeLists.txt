# render/ tests. test_render needs no GL; test_render_gl runs every GL back-end that initialises
# here (a missing one is skipped with a message) plus the null back-end.
add_executable(test_render
  camera_test.cpp
  gimbal_test.cpp
  image_kinematics_test.cpp
  detector_test.cpp
  labels_test.cpp
  oracle_test.cpp
  sensor_test.cpp
  camera_effects_test.cpp)
target_link_libraries(test_render PRIVATE isim_render GTest::gtest_main)
gtest_discover_tests(test_render PROPERTIES LABELS unit)

add_executable(test_render_gl render_gl_test.cpp)
target_link_libraries(test_render_gl PRIVATE isim_render GTest::gtest_main)
gtest_discover_tests(test_render_gl PROPERTIES LABELS unit)
