# perception/: what the camera's detections are judged by: labelled synthetic datasets of onboard
# frames (`interceptsim dataset`, dataset.hpp) and the evaluation of a scenario's detector on
# them by distance band (`interceptsim detection`, detection_eval.hpp).
add_library(isim_perception
  src/contact_sheet.cpp
  src/dataset.cpp
  src/dataset_sampling.cpp
  src/detection_eval.cpp
  src/frame_counts.cpp)
target_include_directories(isim_perception PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_perception PUBLIC isim_scenarios isim_render
  PRIVATE Threads::Threads nlohmann_json::nlohmann_json)
