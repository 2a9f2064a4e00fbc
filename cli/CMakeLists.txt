# cli/: the interceptsim command. Thin: each cmd_*.cpp parses one subcommand's arguments, calls
# a library function and maps exceptions to exit codes (0 ok, 1 runtime failure, 2 bad input).
add_executable(interceptsim
  main.cpp
  cmd_batch.cpp
  cmd_bench.cpp
  cmd_certify.cpp
  cmd_dataset.cpp
  cmd_detection.cpp
  cmd_fly.cpp
  cmd_particle.cpp
  cmd_report.cpp
  cmd_snapshot.cpp
  cmd_train.cpp
  cmd_verify.cpp
  method_command.cpp
  reports_plot.cpp)
target_link_libraries(interceptsim PRIVATE isim_campaign isim_perception isim_flight isim_scenarios isim_render
  isim_policy isim_method isim_nn CLI11::CLI11)
