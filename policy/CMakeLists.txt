# policy/: Policy interface, built-in policies, plug-in loaders, the paper's method. Depends on
# base/ (and render/'s image kinematics), never on sim/.
#
# The paper's method (src/method/, include/isim/policy/method/):
#   isim_nn      - Eigen MLP evaluator + JSON policy-file loader. The simulator's hot path links
#                  this one.
#   isim_method  - problem, dataset search, verification, certification (sound bounds of the
#                  network and of D, branch and bound), particle simulation, the case study
#                  and network training. Training is LibTorch code in the isim_torch module
#                  (below), loaded when a network is first trained: no library links LibTorch.
add_library(isim_nn
  src/method/nn_mlp.cpp
  src/method/nn_policy_file.cpp)
target_include_directories(isim_nn PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_nn PUBLIC isim_base Eigen3::Eigen nlohmann_json::nlohmann_json)

add_library(isim_method
  src/method/certify.cpp
  src/method/certify_output.cpp
  src/method/certify_regions.cpp
  src/method/dataset.cpp
  src/method/mlp_bounds.cpp
  src/method/paper_ibvs.cpp
  src/method/paper_ibvs_certify.cpp
  src/method/paper_ibvs_train.cpp
  src/method/particle.cpp
  src/method/problem.cpp
  src/method/solver.cpp
  src/method/tanh_relaxation.cpp
  src/method/training.cpp
  src/method/verification.cpp)
target_link_libraries(isim_method PUBLIC isim_nn isim_image_kinematics PRIVATE isim_policy Threads::Threads)

# isim_policy: the Policy interface, the policy kinds' registry (registry.hpp), the built-in
# policies (paper_nn, ibvs, pn, pursuit) and the plug-in loaders: shared-library policies (C ABI
# of plugin_abi.h, dlopen) and TorchScript policies (the observation vector, the module path,
# and Torch(), torch_module.hpp, which loads the isim_torch module). No LibTorch here.
# Relative policy files (e.g. policy/networks/paper_ibvs.json) not found as given or beside the
# scenario resolve against isim::DataDir() (the source tree, or the installed data folder).
add_library(isim_policy
  src/registry.cpp
  src/builtin/builtin_policies.cpp
  src/builtin/frames.cpp
  src/plugins/plugin_policy.cpp
  src/plugins/torchscript_policy.cpp
  src/plugins/torch_loader.cpp)
target_include_directories(isim_policy PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_policy PUBLIC isim_base isim_nn isim_image_kinematics Eigen3::Eigen PRIVATE ${CMAKE_DL_LIBS})

# Run-time modules and plug-ins:
#   isim_torch           - the module (libisim_torch.so in ${CMAKE_BINARY_DIR}/lib, installed in
#                          lib/interceptsim): the LibTorch code of TorchScript policies and of
#                          training. The only target that links LibTorch. Its own copies of our
#                          static libraries are kept local (--exclude-libs), its one export is
#                          the entry point isim_module_isim_torch.
#   isim_example_plugin  - the example plug-in (policy/examples/example_plugin.c), a MODULE in
#                          ${CMAKE_BINARY_DIR}/lib; tests load it.
isim_add_runtime_module(isim_torch
  SOURCES src/torch/torch_module.cpp src/torch/torchscript_libtorch.cpp src/torch/training_libtorch.cpp
  LINK isim_policy isim_nn torch Threads::Threads)
# LibTorch's headers are not -Wextra clean; keep our warnings, silence theirs.
get_target_property(_torch_inc torch INTERFACE_INCLUDE_DIRECTORIES)
if(_torch_inc)
  target_include_directories(isim_torch SYSTEM PRIVATE ${_torch_inc})
endif()

# isim_plugin_abi: the plug-in C ABI alone (include/isim/policy/plugin_abi.h), header only, no
# dependencies; exported as InterceptSim::plugin_abi for plug-ins built outside (cmake/Install.cmake).
add_library(isim_plugin_abi INTERFACE)
target_include_directories(isim_plugin_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
set_target_properties(isim_plugin_abi PROPERTIES EXPORT_NAME plugin_abi)

# A plain C shared object, built exactly as README-plugins.md tells users to build theirs.
add_library(isim_example_plugin MODULE examples/example_plugin.c)
target_link_libraries(isim_example_plugin PRIVATE isim_plugin_abi)
set_target_properties(isim_example_plugin PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_link_libraries(isim_example_plugin PRIVATE m)
