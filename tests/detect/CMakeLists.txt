# Tests of render/detector_training (the isim_detect package: letterbox, target assignment and
# decode, training on a synthetic set, ONNX export), pytest run by Debian's /usr/bin/python3;
# label detect. One ctest per file. Needs Debian's python3-torch, python3-numpy, python3-pil,
# python3-yaml and python3-pytest (.ci/install-deps installs them); without them the
# configuration stops and says so, unless -DISIM_DETECT_TESTS=OFF leaves these tests out.
option(ISIM_DETECT_TESTS "Test render/detector_training (needs python3-torch, python3-pil)" ON)
if(NOT ISIM_DETECT_TESTS)
  return()
endif()
execute_process(COMMAND /usr/bin/python3 -c "import torch, numpy, PIL, yaml, pytest"
                RESULT_VARIABLE isim_detect_deps OUTPUT_QUIET ERROR_VARIABLE isim_detect_err)
if(NOT isim_detect_deps EQUAL 0)
  message(FATAL_ERROR "tests/detect: /usr/bin/python3 cannot import torch, numpy, PIL, yaml and pytest (${isim_detect_err}); "
                      "apt-get install python3-torch python3-numpy python3-pil python3-yaml python3-pytest, or configure with -DISIM_DETECT_TESTS=OFF")
endif()
foreach(name letterbox targets data train export)
  add_test(NAME detect.${name}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(detect.${name} PROPERTIES
    LABELS "detect"
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/render/detector_training;OMP_NUM_THREADS=1")
endforeach()
