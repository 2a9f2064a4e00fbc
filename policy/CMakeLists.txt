# policy/: Policy interface, built-in policies, plug-in loaders, the paper's method.
#
# The paper's method (src/method/, include/isim/policy/method/):
#   isim_nn      - Eigen MLP evaluator + JSON policy-file loader. No LibTorch: the simulator's
#                  hot path links this one. Sources: src/method/nn_*.cpp.
#   isim_method  - the whole method: problem, dataset search, LibTorch training, verification,
#                  particle simulation, the case study. Links torch.
#                  Built from isim_method_core (everything that does not need LibTorch)
#                  plus the training sources (src/method/train*.cpp, *_train.cpp). Code that
#                  only verifies or simulates may link isim_method_core and skip loading
#                  LibTorch (~0.5 s per process: libtorch's CMake config forces it in with
#                  --no-as-needed).
# (The Policy interface and plug-in loaders of a later issue get their own sources/targets.)

file(GLOB ISIM_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/method/nn_*.cpp)
add_library(isim_nn ${ISIM_NN_SOURCES})
target_include_directories(isim_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_nn PUBLIC isim_sim Eigen3::Eigen nlohmann_json::nlohmann_json)

file(GLOB ISIM_METHOD_ALL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/method/*.cpp)
set(ISIM_METHOD_CORE_SOURCES ${ISIM_METHOD_ALL_SOURCES})
list(FILTER ISIM_METHOD_CORE_SOURCES EXCLUDE REGEX "/(nn_[^/]*|train[^/]*|[^/]*_train)\\.cpp$")
set(ISIM_METHOD_TRAIN_SOURCES ${ISIM_METHOD_ALL_SOURCES})
list(FILTER ISIM_METHOD_TRAIN_SOURCES INCLUDE REGEX "/(train[^/]*|[^/]*_train)\\.cpp$")

add_library(isim_method_core ${ISIM_METHOD_CORE_SOURCES})
target_include_directories(isim_method_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_method_core PUBLIC isim_nn PRIVATE Threads::Threads)

add_library(isim_method ${ISIM_METHOD_TRAIN_SOURCES})
target_link_libraries(isim_method PUBLIC isim_method_core PRIVATE torch Threads::Threads)
# LibTorch's headers are not -Wextra clean; keep our warnings, silence theirs.
get_target_property(_torch_inc torch INTERFACE_INCLUDE_DIRECTORIES)
if(_torch_inc)
  target_include_directories(isim_method SYSTEM PRIVATE ${_torch_inc})
endif()

# The Policy interface, built-in policies and plug-in loaders (policy plug-in issue).
include(${CMAKE_CURRENT_SOURCE_DIR}/policies.cmake)
