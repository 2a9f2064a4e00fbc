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
  src/renderer.cpp
  src/detect/colour_check.cpp
  src/detect/detection.cpp
  src/detect/hsv_detector.cpp
  src/detect/target_detector.cpp
  src/detect/detect_regions.cpp
  src/sensor/image_tracker.cpp
  src/sensor/oracle.cpp
  src/sensor/sensor.cpp
  src/effects/camera_effects.cpp
  src/bench.cpp
  src/video/hud.cpp
  src/video/video_writer.cpp
  src/media/image_files.cpp)
target_include_directories(isim_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# OpenCV's light modules only: its DNN module is the learned detector's (isim_onnx below), its
# image and video file modules (imgcodecs, videoio: GDAL, FFmpeg, GStreamer behind them) are in
# the isim_media module (image_files.hpp).
target_link_libraries(isim_render PUBLIC isim_base isim_image_kinematics Eigen3::Eigen
  opencv_core opencv_imgproc opencv_calib3d)

isim_add_runtime_module(isim_media SOURCES src/media/media_module.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include LINK isim_base opencv_core opencv_imgcodecs opencv_videoio)

# The learned detector (onnx_detector.hpp): letterbox, decoders, NMS and cv::dnn inference, as a
# static library (the tests link it) and as the isim_onnx module (libisim_onnx.so in
# ${CMAKE_BINARY_DIR}/lib, installed in lib/interceptsim) that isim_render loads on first use
# (src/detect/onnx_module.hpp): only what uses it loads OpenCV's DNN module.
add_library(isim_render_onnx src/detect/onnx_detector.cpp)
target_link_libraries(isim_render_onnx PUBLIC isim_render opencv_dnn)
isim_add_runtime_module(isim_onnx SOURCES src/detect/onnx_module.cpp LINK isim_render_onnx)

# The OpenGL renderers: the isim_gl module (libisim_gl.so in ${CMAKE_BINARY_DIR}/lib, installed
# in lib/interceptsim, src/gl/backends.hpp), the only target that links OSMesa or EGL (Mesa and
# LLVM behind llvmpipe), loaded the first time a GL back-end is asked for. The GL drawing code
# loads its entry points through the back-end, so nothing links libGL.
set(ISIM_RENDER_BACKENDS "null")
if(TARGET PkgConfig::OSMESA OR TARGET PkgConfig::EGL)
  isim_add_runtime_module(isim_gl
    SOURCES src/gl/gl_module.cpp src/gl/gl_api.cpp src/gl/gl_meshes.cpp src/gl/gl_projection.cpp
            src/gl/gl_renderer.cpp src/gl/gl_scene.cpp src/gl/gl_shaders.cpp
            src/gl/gl_outdoor_shaders.cpp src/gl/gl_daylight.cpp src/gl/gl_noise.cpp
    INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/src/gl LINK isim_render)
endif()
# Which back-ends this build has: compiled into the module, and known to isim_render
# (BackendCompiledIn, renderer.hpp).
foreach(backend osmesa egl)
  string(TOUPPER ${backend} BACKEND)
  if(TARGET PkgConfig::${BACKEND})
    target_sources(isim_gl PRIVATE src/gl/backend_${backend}.cpp)
    target_link_libraries(isim_gl PRIVATE PkgConfig::${BACKEND})
    target_compile_definitions(isim_gl PRIVATE ISIM_RENDER_HAVE_${BACKEND}=1)
    target_compile_definitions(isim_render PRIVATE ISIM_RENDER_HAVE_${BACKEND}=1)
    list(APPEND ISIM_RENDER_BACKENDS ${backend})
  endif()
endforeach()
message(STATUS "isim_render back-ends: ${ISIM_RENDER_BACKENDS}")
