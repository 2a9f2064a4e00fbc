# Tests of the interceptsim Python package (python/), pytest from Debian's python3-pytest run by
# the build venv's python (cmake/Venv.cmake: the package installed from <build>/python); label
# python. One ctest per file; conftest.py gives the paths (source tree, CLI).
if(NOT ISIM_PYTHON)
  return()
endif()
isim_add_pytests(python NAMES api_contract env_equals_fly vector_env gym_conventions spaces bad_input
                 runs_and_campaigns
                 LABELS "python;integration"
                 ENVIRONMENT "ISIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "ISIM_CLI=$<TARGET_FILE:interceptsim>" "ISIM_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/work_@NAME@")
