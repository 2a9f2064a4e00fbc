# Tests of policy/rl (the isim_rl package: the paper actor in PyTorch, its policy-file export,
# PPO, evaluation, the CLI), pytest run by Debian's /usr/bin/python3 against the interceptsim
# package in the build tree; labels python and integration. One ctest per file. Needs Debian's
# python3-torch, python3-scipy and python3-yaml (.ci/install-deps installs them); without them the
# configuration stops and says so, unless -DISIM_RL_TESTS=OFF leaves these tests out.
option(ISIM_RL_TESTS "Test policy/rl (needs python3-torch, python3-scipy, python3-yaml)" ON)
if(NOT ISIM_PYTHON OR NOT ISIM_RL_TESTS)
  return()
endif()
execute_process(COMMAND /usr/bin/python3 -c "import torch, scipy, yaml, pytest"
                RESULT_VARIABLE isim_rl_deps OUTPUT_QUIET ERROR_VARIABLE isim_rl_err)
if(NOT isim_rl_deps EQUAL 0)
  message(FATAL_ERROR "tests/rl: /usr/bin/python3 cannot import torch, scipy, yaml and pytest (${isim_rl_err}); "
                      "apt-get install python3-torch python3-scipy python3-yaml python3-pytest, or configure with -DISIM_RL_TESTS=OFF")
endif()
foreach(name actor export ppo evaluate cli experiment)
  add_test(NAME rl.${name}
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(rl.${name} PROPERTIES
    LABELS "python;integration"
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/policy/rl;ISIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ISIM_CLI=$<TARGET_FILE:interceptsim>;OMP_NUM_THREADS=1")
endforeach()
