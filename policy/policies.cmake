# isim_policy: the Policy interface and the built-in policies (paper_nn, ibvs, pn, pursuit).
# No LibTorch here; TorchScript and shared-library plug-ins are in plugins.cmake.
file(GLOB ISIM_POLICY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/builtin/*.cpp)
add_library(isim_policy ${ISIM_POLICY_SOURCES})
target_include_directories(isim_policy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isim_policy PUBLIC isim_sim isim_nn Eigen3::Eigen)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plugins.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/plugins.cmake)
endif()
# Relative policy files (e.g. policy/networks/paper_ibvs.json) resolve against the source tree.
target_compile_definitions(isim_policy PRIVATE ISIM_POLICY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
