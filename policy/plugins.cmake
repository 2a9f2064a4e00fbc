# Policy plug-ins (included from policies.cmake, after isim_policy):
#   isim_policy_plugin   - loads shared-library policies (C ABI of plugin_abi.h) with dlopen.
#                          No LibTorch.
#   isim_policy_torch    - TorchScript policies. Links torch (loading LibTorch costs ~0.5 s per
#                          process), so only link it where TorchScript policies are wanted.
#   isim_example_plugin  - the example plug-in (policy/examples/example_plugin.c), a MODULE in
#                          ${CMAKE_BINARY_DIR}/lib; tests load it.
add_library(isim_policy_plugin ${CMAKE_CURRENT_SOURCE_DIR}/src/plugins/plugin_policy.cpp)
target_link_libraries(isim_policy_plugin PUBLIC isim_policy PRIVATE ${CMAKE_DL_LIBS})

add_library(isim_policy_torch ${CMAKE_CURRENT_SOURCE_DIR}/src/plugins/torchscript_policy.cpp)
target_link_libraries(isim_policy_torch PUBLIC isim_policy PRIVATE torch)
# LibTorch's headers are not -Wextra clean; keep our warnings, silence theirs.
get_target_property(_isim_torch_inc torch INTERFACE_INCLUDE_DIRECTORIES)
if(_isim_torch_inc)
  target_include_directories(isim_policy_torch SYSTEM PRIVATE ${_isim_torch_inc})
endif()

# A plain C shared object, built exactly as README-plugins.md tells users to build theirs.
add_library(isim_example_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/examples/example_plugin.c)
target_include_directories(isim_example_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(isim_example_plugin PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_link_libraries(isim_example_plugin PRIVATE m)
