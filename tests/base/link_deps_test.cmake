cmake_minimum_required(VERSION 3.20)
# The floors' link dependencies (issue "the house"): render/ and policy/ link neither CVODE nor
# Bullet, base/ and the controller link nothing of the simulator, no library links LibTorch, MPI,
# Mesa or OpenCV's DNN, image-file and video modules, and — as a check that the test can see such
# a dependency at all — the simulator does link CVODE and Bullet and the modules link what they
# wrap.
# Run as: cmake -DCLOSURE=<build>/link_closure -P link_deps_test.cmake
include(${CMAKE_CURRENT_LIST_DIR}/../support/report_failures.cmake)
set(failures "")

# forbid(REGEX WHY target...): each target's link closure has nothing matching REGEX.
function(forbid regex why)
  foreach(t ${ARGN})
    file(STRINGS ${CLOSURE}/${t}.txt deps)
    foreach(d ${deps})
      if(d MATCHES "${regex}")
        list(APPEND failures "${t} links ${d} (${why})")
      endif()
    endforeach()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()
# require(TARGET REGEX): TARGET's closure shows REGEX (a positive control), if TARGET exists.
function(require target regex)
  if(NOT EXISTS ${CLOSURE}/${target}.txt)
    return()
  endif()
  file(STRINGS ${CLOSURE}/${target}.txt deps)
  string(REPLACE ";" " " deps_text "${deps}")
  if(NOT deps_text MATCHES "${regex}")
    list(APPEND failures "${target}'s closure does not show ${regex}: the test cannot see it (${deps_text})")
  endif()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()

set(below_sim isim_base isim_control isim_image_kinematics isim_render isim_nn isim_method isim_policy)
forbid("sundials|SUNDIALS|[Bb]ullet|BULLET" "below the physics" ${below_sim})
forbid("^isim_sim$" "below the simulator" ${below_sim})
forbid("opencv|OpenCV|torch|OSMESA|EGL|isim_" "base/ is the floor" isim_base)
# A process pays only for what it uses: LibTorch, Open MPI, Mesa and OpenCV's DNN, image-file
# and video modules are linked by the run-time modules alone (isim/base/module_loader.hpp), never
# by a library (nor, through one, by the CLI or the Python package).
forbid("torch|c10|[Mm][Pp][Ii]|opencv_dnn|opencv_imgcodecs|opencv_videoio|OSMESA|EGL" "only a run-time module may"
       ${below_sim} isim_sim isim_scenarios isim_flight isim_campaign isim_perception)
# The positive controls; isim_mpi and isim_gl exist only with MPI and a GL back-end.
require(isim_sim "sundials|SUNDIALS")
require(isim_sim "[Bb]ullet|BULLET")
require(isim_torch "torch")
require(isim_onnx "opencv_dnn")
require(isim_media "opencv_imgcodecs")
require(isim_mpi "MPI")
require(isim_gl "OSMESA|EGL")
foreach(m isim_torch isim_onnx isim_media)
  if(NOT EXISTS ${CLOSURE}/${m}.txt)
    list(APPEND failures "no link closure of the module ${m}")
  endif()
endforeach()
isim_report_failures("link layering")
