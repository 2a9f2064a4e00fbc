# policy/: Policy interface, built-in policies, plug-in loaders, the paper's method.
#
# The paper's method (src/method/, include/isim/policy/method/) builds two libraries:
#   isim_nn     - Eigen MLP evaluator + JSON policy-file loader. No LibTorch: the simulator's
#                 hot path links this one. Sources: src/method/nn_*.cpp.
#   isim_method - problem, dataset search, LibTorch training, verification, particle simulation,
#                 the case study. Sources: the other src/method/*.cpp.
# (The Policy interface and plug-in loaders of a later issue get their own folders/targets.)

file(GLOB ISIM_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/method/nn_*.cpp)
add_library(isim_nn ${ISIM_NN_SOURCES})
target_include_directories(isim_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_nn PUBLIC isim_sim Eigen3::Eigen nlohmann_json::nlohmann_json)

file(GLOB ISIM_METHOD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/method/*.cpp)
list(FILTER ISIM_METHOD_SOURCES EXCLUDE REGEX "/nn_[^/]*\\.cpp$")
add_library(isim_method ${ISIM_METHOD_SOURCES})
target_include_directories(isim_method PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_method PUBLIC isim_nn PRIVATE torch Threads::Threads)
# LibTorch's headers are not -Wextra clean; keep our warnings, silence theirs.
get_target_property(_torch_inc torch INTERFACE_INCLUDE_DIRECTORIES)
if(_torch_inc)
  target_include_directories(isim_method SYSTEM PRIVATE ${_torch_inc})
endif()
