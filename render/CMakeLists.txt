# render/: camera model, strapdown->gimbal conversion, image kinematics, off-screen renderers
# (OSMesa, EGL, null), the target detectors (HSV colour, ONNX through cv::dnn), oracle sensor, the camera sensor in the loop and the
# render benchmark, the video HUD and the MP4 writer. OSMesa and EGL are optional at build time:
# a missing one is left out and asking for it at run time throws a message naming the package to
# install. Depends on base/ only (no CVODE, no Bullet).

# The image kinematics (projection, L_s, L_s', the case study's D) alone: Eigen only, so the
# paper's method and the policies use it without linking OpenCV or GL.
add_library(isim_image_kinematics src/image_kinematics.cpp)
target_include_directories(isim_image_kinematics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_image_kinematics PUBLIC Eigen3::Eigen)

add_library(isim_render
  src/camera.cpp
  src/gimbal.cpp
  src/scene.cpp
  src/renderer.cpp
  src/detector.cpp
  src/labels.cpp
  src/target_detector.cpp
  src/onnx_detector.cpp
  src/oracle.cpp
  src/sensor.cpp
  src/camera_effects.cpp
  src/world_sample.cpp
  src/bench.cpp
  src/hud.cpp
  src/video_writer.cpp)
target_include_directories(isim_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(isim_render PUBLIC isim_base isim_image_kinematics Eigen3::Eigen ${OpenCV_LIBS})

# The GL drawing code loads its entry points through the back-end, so nothing links libGL.
set(ISIM_RENDER_BACKENDS "null")
if(TARGET PkgConfig::OSMESA)
  target_sources(isim_render PRIVATE src/backend_osmesa.cpp)
  target_link_libraries(isim_render PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(isim_render PRIVATE ISIM_RENDER_HAVE_OSMESA=1)
  list(APPEND ISIM_RENDER_BACKENDS "osmesa")
endif()
if(TARGET PkgConfig::EGL)
  target_sources(isim_render PRIVATE src/backend_egl.cpp)
  target_link_libraries(isim_render PRIVATE PkgConfig::EGL)
  target_compile_definitions(isim_render PRIVATE ISIM_RENDER_HAVE_EGL=1)
  list(APPEND ISIM_RENDER_BACKENDS "egl")
endif()
if(TARGET PkgConfig::OSMESA OR TARGET PkgConfig::EGL)
  target_sources(isim_render PRIVATE
    src/gl_api.cpp
    src/gl_meshes.cpp
    src/gl_projection.cpp
    src/gl_renderer.cpp
    src/gl_scene.cpp
    src/gl_shaders.cpp)
endif()
message(STATUS "isim_render back-ends: ${ISIM_RENDER_BACKENDS}")
