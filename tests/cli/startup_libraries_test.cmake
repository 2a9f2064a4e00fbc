cmake_minimum_required(VERSION 3.20)
# A process pays only for what it uses (issue 21): the interceptsim executable and the Python
# package's _core module link neither LibTorch, Open MPI, Mesa nor OpenCV's DNN, image-file or
# video modules, and the dynamic loader's own record (LD_DEBUG=files) shows which shared objects
# a command loaded:
#   --help, fly of an oracle scenario, verify: none of them;
#   fly of an HSV-rendered scenario: the isim_gl module (Mesa) only;
#   train: the isim_torch module and LibTorch; fly of a learned-detector scenario: isim_onnx and
#   OpenCV's DNN module; snapshot: isim_media and imgcodecs (the positive controls: the check
#   sees a load when there is one).
# Run as: cmake -DCLI=... -DCORE=... -DSOURCE=... -DWORK=... -P startup_libraries_test.cmake
set(heavy "libtorch|libc10|libmpi|libopen-pal|libopencv_dnn|libopencv_imgcodecs|libopencv_videoio|libgdal|libavcodec|libOSMesa|libEGL_mesa|libLLVM|libisim_")
include(${CMAKE_CURRENT_LIST_DIR}/../support/report_failures.cmake)
set(failures "")
foreach(binary ${CLI} ${CORE})
  if(binary STREQUAL "" OR NOT EXISTS ${binary})
    continue()
  endif()
  execute_process(COMMAND ldd ${binary} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    list(APPEND failures "ldd ${binary} failed")
  endif()
  string(REGEX MATCHALL "(${heavy})[^ \t\n]*" found "${out}")
  if(found)
    list(APPEND failures "${binary} links ${found}")
  endif()
endforeach()

# loaded(VAR ARGS...): the heavy shared objects interceptsim ARGS loaded, into VAR.
function(loaded var)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=files LD_DEBUG_OUTPUT=${WORK}/ld ${CLI} ${ARGN}
                  OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    list(APPEND failures "interceptsim ${ARGN} exited ${rc}: ${err}")
    set(failures "${failures}" PARENT_SCOPE)
  endif()
  file(GLOB logs ${WORK}/ld.*)
  set(text "")
  foreach(l ${logs})
    file(READ ${l} t)
    string(APPEND text "${t}")
  endforeach()
  file(REMOVE ${logs})
  string(REGEX MATCHALL "file=[^ \t\n]*(${heavy})[^ \t\n]*" found "${text}")
  list(REMOVE_DUPLICATES found)
  set(${var} "${found}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
loaded(help --help)
loaded(oracle fly ${SOURCE}/scenarios/paper_balloon_15ms.yaml --out ${WORK}/oracle)
loaded(verify verify ${SOURCE}/policy/networks/paper_ibvs.json --out ${WORK}/verify)
foreach(case help oracle)
  if(${case})
    list(APPEND failures "'${case}' loaded ${${case}}")
  endif()
endforeach()
# verify draws its maps in Python (matplotlib), not through the modules.
if(verify)
  list(APPEND failures "'verify' loaded ${verify}")
endif()
loaded(hsv fly ${SOURCE}/scenarios/paper_balloon_15ms_hsv.yaml --out ${WORK}/hsv)
if(NOT hsv MATCHES "libisim_gl" OR hsv MATCHES "libisim_(torch|onnx|media|mpi)|libtorch|libopencv_dnn|libgdal")
  list(APPEND failures "the rendered HSV flight should load the isim_gl module and nothing else heavy (loaded: ${hsv})")
endif()
loaded(train train ${SOURCE}/tests/policy/data/small_train.yaml --out ${WORK}/train/policy.json --quiet)
if(NOT train MATCHES "libisim_torch" OR NOT train MATCHES "libtorch" OR train MATCHES "libisim_(gl|onnx|media|mpi)")
  list(APPEND failures "train should load the isim_torch module and LibTorch, nothing else heavy (loaded: ${train})")
endif()
loaded(learned fly ${SOURCE}/scenarios/paper_balloon_15ms_learned.yaml --out ${WORK}/learned)
if(NOT learned MATCHES "libisim_onnx" OR NOT learned MATCHES "libopencv_dnn" OR learned MATCHES "libisim_(torch|mpi)|libtorch")
  list(APPEND failures "the learned detector should load the isim_onnx module and OpenCV DNN (loaded: ${learned})")
endif()
loaded(snapshot snapshot ${SOURCE}/scenarios/camera_flyby.yaml --t 1 --out ${WORK}/snapshot.png)
if(NOT snapshot MATCHES "libisim_media" OR NOT snapshot MATCHES "libopencv_imgcodecs")
  list(APPEND failures "snapshot should load the isim_media module and OpenCV imgcodecs (loaded: ${snapshot})")
endif()
isim_report_failures("start-up libraries")
