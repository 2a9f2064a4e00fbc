# Tests of learning/rl (the isim_rl package: the paper actor in PyTorch, its policy-file export,
# PPO, evaluation, the CLI), pytest run by the build venv's python (cmake/Venv.cmake: isim_rl and
# interceptsim installed there); labels python and integration. One ctest per file. Needs Debian's
# python3-torch, python3-scipy and python3-yaml (.ci/install-deps installs them); without them the
# configuration stops and says so, unless -DISIM_RL_TESTS=OFF leaves these tests out.
option(ISIM_RL_TESTS "Test learning/rl (needs python3-torch, python3-scipy, python3-yaml)" ON)
if(NOT ISIM_PYTHON OR NOT ISIM_RL_TESTS)
  return()
endif()
isim_require_python_modules(tests/rl "torch;scipy;yaml;pytest"
                            "python3-torch;python3-scipy;python3-yaml;python3-pytest" ISIM_RL_TESTS)
isim_add_pytests(rl NAMES actor export ppo native keep_start lyapunov_constraint evaluate cli experiment LABELS "python;integration"
                 ENVIRONMENT "ISIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "ISIM_CLI=$<TARGET_FILE:interceptsim>" "OMP_NUM_THREADS=1")
