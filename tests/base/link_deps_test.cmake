cmake_minimum_required(VERSION 3.20)
# The floors' link dependencies (issue "the house"): render/ and policy/ link neither CVODE nor
# Bullet, base/ and the controller link nothing of the simulator, no library links LibTorch, MPI
# or OpenCV's DNN module, and — as a check that the test can see such a dependency at all — the
# simulator does link CVODE and Bullet and the modules link what they wrap.
# Run as: cmake -DCLOSURE=<build>/link_closure -P link_deps_test.cmake
set(forbidden "sundials|SUNDIALS|[Bb]ullet|BULLET")
set(clean isim_base isim_control isim_image_kinematics isim_render isim_nn isim_method_core isim_method
          isim_policy)
set(failures "")
foreach(t ${clean})
  file(STRINGS ${CLOSURE}/${t}.txt deps)
  foreach(d ${deps})
    if(d MATCHES "${forbidden}")
      list(APPEND failures "${t} links ${d}")
    endif()
  endforeach()
endforeach()
# The floors below the simulator do not link it; base/ links no GL, OpenCV or torch either.
foreach(t isim_base isim_control isim_image_kinematics isim_render isim_nn isim_method_core isim_policy)
  file(STRINGS ${CLOSURE}/${t}.txt deps)
  if("isim_sim" IN_LIST deps)
    list(APPEND failures "${t} links isim_sim")
  endif()
endforeach()
file(STRINGS ${CLOSURE}/isim_base.txt deps)
foreach(d ${deps})
  if(d MATCHES "opencv|OpenCV|torch|OSMESA|EGL|isim_")
    list(APPEND failures "isim_base links ${d}")
  endif()
endforeach()
# A process pays only for what it uses: LibTorch, Open MPI, Mesa (OSMesa, EGL) and OpenCV's DNN,
# image-file and video modules are linked by
# the run-time modules alone (isim/base/module_loader.hpp), never by a library (nor, through
# one, by the CLI or the Python package); the modules do link them (the positive control).
set(heavy "torch|c10|[Mm][Pp][Ii]|opencv_dnn|opencv_imgcodecs|opencv_videoio|OSMESA|EGL")
foreach(t isim_base isim_control isim_sim isim_image_kinematics isim_render isim_nn isim_method_core
          isim_method isim_policy isim_scenarios isim_flight
          isim_campaign isim_perception)
  file(STRINGS ${CLOSURE}/${t}.txt deps)
  foreach(d ${deps})
    if(d MATCHES "${heavy}")
      list(APPEND failures "${t} links ${d} (only a run-time module may)")
    endif()
  endforeach()
endforeach()
foreach(pair "isim_torch:torch" "isim_onnx:opencv_dnn" "isim_mpi:MPI" "isim_gl:OSMESA|EGL"
             "isim_media:opencv_imgcodecs")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 module)
  list(GET pair 1 lib)
  if(EXISTS ${CLOSURE}/${module}.txt)
    file(STRINGS ${CLOSURE}/${module}.txt deps)
    string(REPLACE ";" " " deps_text "${deps}")
    if(NOT deps_text MATCHES "${lib}")
      list(APPEND failures "the module ${module} does not show ${lib}: the test cannot see it (${deps_text})")
    endif()
  elseif(NOT module MATCHES "^isim_(mpi|gl)$")  # optional: built only with MPI / a GL back-end
    list(APPEND failures "no link closure of the module ${module}")
  endif()
endforeach()
# Positive control: the simulator links CVODE and Bullet, so the closure does show them.
file(STRINGS ${CLOSURE}/isim_sim.txt deps)
string(REPLACE ";" " " deps_text "${deps}")
if(NOT deps_text MATCHES "sundials|SUNDIALS" OR NOT deps_text MATCHES "[Bb]ullet|BULLET")
  list(APPEND failures "isim_sim's closure does not show CVODE and Bullet: the test cannot see them (${deps_text})")
endif()
if(failures)
  list(JOIN failures "\n  " msg)
  message(FATAL_ERROR "layering violated:\n  ${msg}")
endif()
message(STATUS "link layering ok")
