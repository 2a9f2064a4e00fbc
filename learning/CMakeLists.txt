# learning/: the Python packages isim_rl (rl/) and isim_detect (detect/), installed into the build
# venv by cmake/Venv.cmake; here, isim_rl's native kernels: the PPO update and the networks'
# forward passes in C++ (rl/native/, pybind11 module isim_rl._native, copied into the package by
# cmake/Venv.cmake). Without them isim_rl trains with PyTorch alone (PPOConfig.backend "torch").
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
pybind11_add_module(isim_rl_native MODULE NO_EXTRAS
  rl/native/module.cpp
  rl/native/mlp.cpp
  rl/native/ppo_learner.cpp)
target_link_libraries(isim_rl_native PRIVATE Eigen3::Eigen)
# AVX2 and FMA when the build machine has them (the module is built where it runs): Eigen's
# matrix products and exp then take 4 doubles a step instead of 2.
include(CheckCXXSourceRuns)
check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                      ISIM_HOST_HAS_AVX2_FMA)
if(ISIM_HOST_HAS_AVX2_FMA)
  target_compile_options(isim_rl_native PRIVATE -mavx2 -mfma)
endif()
set_target_properties(isim_rl_native PROPERTIES
  OUTPUT_NAME _native
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/learning/rl)
