# render/ tests. test_render needs no GL; test_render_gl runs every GL back-end that initialises
# here (a missing one is skipped with a message) plus the null back-end.
add_executable(test_render
  camera_test.cpp
  gimbal_test.cpp
  image_kinematics_test.cpp
  detector_test.cpp
  labels_test.cpp
  oracle_test.cpp
  onnx_detector_test.cpp
  sensor_test.cpp
  image_tracker_test.cpp
  detect_regions_test.cpp
  colour_check_test.cpp
  camera_effects_test.cpp)
target_link_libraries(test_render PRIVATE isim_render isim_render_onnx GTest::gtest_main)
# The tiny ONNX models (tests/render/make_tiny_onnx.py writes them).
target_compile_definitions(test_render PRIVATE ISIM_RENDER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(test_render PROPERTIES LABELS unit)

add_executable(test_render_gl render_gl_test.cpp onnx_detector_gl_test.cpp outdoor_scene_test.cpp)
target_link_libraries(test_render_gl PRIVATE isim_render isim_render_onnx opencv_imgcodecs GTest::gtest_main)
# The shipped detector model, render/models/balloon_detector.onnx, is looked for in the source tree.
target_compile_definitions(test_render_gl PRIVATE ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Listing its tests (the binary run at build time) took over the default 5 s on a loaded machine.
gtest_discover_tests(test_render_gl DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)
