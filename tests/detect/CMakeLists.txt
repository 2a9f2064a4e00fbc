# Tests of learning/detect (the isim_detect package: letterbox, target assignment and
# decode, the dataset reader, training on a synthetic set, ONNX export), pytest run by the build
# venv's python (cmake/Venv.cmake: isim_detect installed there); label detect. One ctest per
# file. Needs Debian's python3-torch, python3-numpy, python3-pil, python3-yaml and python3-pytest
# (.ci/install-deps installs them); without them the configuration stops and says so, unless
# -DISIM_DETECT_TESTS=OFF leaves these tests out.
option(ISIM_DETECT_TESTS "Test learning/detect (needs python3-torch, python3-pil)" ON)
if(NOT ISIM_DETECT_TESTS)
  return()
endif()
isim_require_python_modules(tests/detect "torch;numpy;PIL;yaml;pytest"
                            "python3-torch;python3-numpy;python3-pil;python3-yaml;python3-pytest" ISIM_DETECT_TESTS)
isim_add_pytests(detect NAMES letterbox targets data train export LABELS detect
                 ENVIRONMENT "OMP_NUM_THREADS=1")
