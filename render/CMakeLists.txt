# render/: camera model, strapdown->gimbal conversion, image kinematics, off-screen renderers
# (OSMesa, EGL, null), the target detectors (HSV colour, ONNX through cv::dnn), oracle sensor, the camera sensor in the loop and the
# render benchmark, the video HUD and the MP4 writer. OSMesa and EGL are optional at build time:
# a missing one is left out and asking for it at run time throws a message naming the package to
# install. Depends on base/ only (no CVODE, no Bullet).

# The image kinematics (projection, L_s, L_s', the case study's D) alone: Eigen only, so the
# paper's method and the policies use it without linking OpenCV or GL.
add_library(isim_image_kinematics src/camera/image_kinematics.cpp)
target_include_directories(isim_image_kinematics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_image_kinematics PUBLIC Eigen3::Eigen)

# src/ by role: camera/ (pinhole model, strapdown -> gimbal), scene/ (what is drawn, world
# samples, labels), sensor/ (the camera sensor in the loop, the oracle), gl/ (the OpenGL
# renderer and its back-ends), detect/ (detections, HSV and ONNX detectors), effects/ (camera
# effects), video/ (HUD, MP4 writer); bench.cpp is the render benchmark.
add_library(isim_render
  src/camera/camera.cpp
  src/camera/gimbal.cpp
  src/scene/scene.cpp
  src/scene/labels.cpp
  src/scene/world_sample.cpp
  src/gl/renderer.cpp
  src/detect/detection.cpp
  src/detect/hsv_detector.cpp
  src/detect/target_detector.cpp
  src/detect/onnx_detector.cpp
  src/sensor/oracle.cpp
  src/sensor/sensor.cpp
  src/effects/camera_effects.cpp
  src/bench.cpp
  src/video/hud.cpp
  src/video/video_writer.cpp)
target_include_directories(isim_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/gl)
target_link_libraries(isim_render PUBLIC isim_base isim_image_kinematics Eigen3::Eigen ${OpenCV_LIBS})

# The GL drawing code loads its entry points through the back-end, so nothing links libGL.
set(ISIM_RENDER_BACKENDS "null")
if(TARGET PkgConfig::OSMESA)
  target_sources(isim_render PRIVATE src/gl/backend_osmesa.cpp)
  target_link_libraries(isim_render PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(isim_render PRIVATE ISIM_RENDER_HAVE_OSMESA=1)
  list(APPEND ISIM_RENDER_BACKENDS "osmesa")
endif()
if(TARGET PkgConfig::EGL)
  target_sources(isim_render PRIVATE src/gl/backend_egl.cpp)
  target_link_libraries(isim_render PRIVATE PkgConfig::EGL)
  target_compile_definitions(isim_render PRIVATE ISIM_RENDER_HAVE_EGL=1)
  list(APPEND ISIM_RENDER_BACKENDS "egl")
endif()
if(TARGET PkgConfig::OSMESA OR TARGET PkgConfig::EGL)
  target_sources(isim_render PRIVATE
    src/gl/gl_api.cpp
    src/gl/gl_meshes.cpp
    src/gl/gl_projection.cpp
    src/gl/gl_renderer.cpp
    src/gl/gl_scene.cpp
    src/gl/gl_shaders.cpp)
endif()
message(STATUS "isim_render back-ends: ${ISIM_RENDER_BACKENDS}")
