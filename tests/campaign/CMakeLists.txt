# campaign/: batch campaigns end to end (the CLI and the library).
add_executable(test_campaign campaign_test.cpp)
target_link_libraries(test_campaign PRIVATE isim_campaign GTest::gtest_main)
target_compile_definitions(test_campaign PRIVATE
  ISIM_CLI="$<TARGET_FILE:interceptsim>" ISIM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/scenarios/data")
add_dependencies(test_campaign interceptsim)
gtest_discover_tests(test_campaign PROPERTIES LABELS integration)

# MPI scale-out of the batch runner (built with MPI only): the same results without mpirun, on
# one rank and on two; --resume on two ranks; input errors on two ranks (issue 6, acceptance 2).
if(ISIM_MPI)
  foreach(mode ranks resume errors)
    add_test(NAME batch_mpi_${mode}
      COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:interceptsim> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
              -DNP_FLAG=${MPIEXEC_NUMPROC_FLAG} -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/paper_balloon_15ms.yaml
              -DBAD=${PROJECT_SOURCE_DIR}/tests/scenarios/data/bad_uniform.yaml
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/batch_mpi_${mode} -DMODE=${mode}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/batch_mpi_test.cmake)
    set_tests_properties(batch_mpi_${mode} PROPERTIES LABELS integration TIMEOUT 300 PROCESSORS 2)
  endforeach()
endif()

# Crash and resume (issue 13): SIGKILL at the test-only fault points and at random moments, a
# full disk (a tmpfs: needs root, skipped otherwise), a plug-in that crashes the process. The
# plug-in is built twice: one that crashes as its config says, one that never does (the reference).
add_library(isim_test_plugin_crash MODULE crash_plugin.c)
target_compile_definitions(isim_test_plugin_crash PRIVATE ISIM_TEST_CRASH)
add_library(isim_test_plugin_nocrash MODULE crash_plugin.c)
foreach(t isim_test_plugin_crash isim_test_plugin_nocrash)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/policy/include)
  target_link_libraries(${t} PRIVATE m)
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
add_executable(test_campaign_crash crash_resume_test.cpp)
target_link_libraries(test_campaign_crash PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_campaign_crash PRIVATE
  ISIM_CLI="$<TARGET_FILE:interceptsim>" ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISIM_CRASH_PLUGIN="$<TARGET_FILE:isim_test_plugin_crash>"
  ISIM_NOCRASH_PLUGIN="$<TARGET_FILE:isim_test_plugin_nocrash>")
add_dependencies(test_campaign_crash interceptsim isim_test_plugin_crash isim_test_plugin_nocrash)
if(ISIM_SANITIZE)
  # The crash plug-in crashes on purpose (a null store, a runaway recursion, abort()): built
  # uninstrumented, and ASan leaves the fatal signals to the batch's crash journal (which these
  # tests test) instead of reporting them itself. Leak checking and the other checks stay on.
  target_compile_options(isim_test_plugin_crash PRIVATE -fno-sanitize=all)
  gtest_discover_tests(test_campaign_crash PROPERTIES LABELS integration ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:handle_segv=0:handle_sigbus=0:handle_sigfpe=0:handle_sigill=0:handle_abort=0")
else()
  gtest_discover_tests(test_campaign_crash PROPERTIES LABELS integration)
endif()

# Faults in the loop (a policy plug-in that fails on purpose, CVODE failures, non-finite states,
# invalid samples): contained in their runs and counted by the summary.
add_library(isim_test_fault_plugin MODULE fault_plugin.cpp)
target_include_directories(isim_test_fault_plugin PRIVATE ${PROJECT_SOURCE_DIR}/policy/include)
add_executable(test_campaign_faults faults_test.cpp)
target_link_libraries(test_campaign_faults PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_campaign_faults PRIVATE ISIM_CLI="$<TARGET_FILE:interceptsim>"
  ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ISIM_FAULT_PLUGIN="$<TARGET_FILE:isim_test_fault_plugin>")
add_dependencies(test_campaign_faults interceptsim isim_test_fault_plugin)
gtest_discover_tests(test_campaign_faults PROPERTIES LABELS integration)
