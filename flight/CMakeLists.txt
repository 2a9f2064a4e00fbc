# flight/: the closed loop of one run, the only place that knows sim/, render/ and policy/
# together: the policy as command source, the camera and intercept observers, the run metrics,
# the policy trace, flying a scenario and writing its files, and re-rendering a flown run to video.
add_library(isim_flight
  src/camera_loop.cpp
  src/fly.cpp
  src/policy_run.cpp
  src/agent_run.cpp
  src/intercept_observer.cpp
  src/make_policy.cpp
  src/policy_command_source.cpp
  src/run_world.cpp
  src/policy_trace.cpp
  src/renderer_cache.cpp
  src/run_metrics.cpp
  src/run_video.cpp)
target_include_directories(isim_flight PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(isim_flight PUBLIC isim_scenarios isim_sim isim_render isim_policy nlohmann_json::nlohmann_json)
