# Fuzz targets (one LLVMFuzzerTestOneInput per source):
#   scenario     scenario text -> LoadScenarioFromNode -> LoadCampaign -> PlanRun/ScenarioForRun
#   policy_json  policy file text -> ParsePolicyJson -> evaluators, paper_nn command, config
#   runs_csv     runs.csv text -> ParseResumeRows (batch --resume), ParseRunsCsv (summary)
# With ISIM_FUZZ=ON (clang) they are libFuzzer executables fuzz_<target> (tests/fuzz/run.sh runs
# them); otherwise each is linked with replay_main.cpp as fuzz_replay_<target>. Either way the
# test fuzz.replay_<target> runs every file of corpus/<target>/ (seeds from the shipped files)
# and crashers/<target>/ (inputs that once failed, kept after their fix) through the target.
set(_fuzz_libs_scenario isim_scenarios)
set(_fuzz_libs_policy_json isim_method)
set(_fuzz_libs_runs_csv isim_campaign)
foreach(t scenario policy_json runs_csv)
  set(_dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/crashers/${t})
    list(APPEND _dirs ${CMAKE_CURRENT_SOURCE_DIR}/crashers/${t})
  endif()
  if(ISIM_FUZZ)
    set(_exe fuzz_${t})
    add_executable(${_exe} fuzz_${t}.cpp)
    target_compile_options(${_exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${_exe} PRIVATE -fsanitize=fuzzer)
    # libFuzzer runs files (not directories: those are corpora it would add to) once each.
    set(_inputs)
    foreach(d ${_dirs})
      file(GLOB _f CONFIGURE_DEPENDS ${d}/*)
      list(APPEND _inputs ${_f})
    endforeach()
    set(_args -runs=1 ${_inputs})
  else()
    set(_exe fuzz_replay_${t})
    add_executable(${_exe} fuzz_${t}.cpp replay_main.cpp)
    set(_args ${_dirs})
  endif()
  target_link_libraries(${_exe} PRIVATE ${_fuzz_libs_${t}})
  target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(t STREQUAL "runs_csv")
    target_include_directories(${_exe} PRIVATE ${PROJECT_SOURCE_DIR}/campaign/src)  # private header
  endif()
  add_test(NAME fuzz.replay_${t} COMMAND ${_exe} ${_args})
  set_tests_properties(fuzz.replay_${t} PROPERTIES LABELS "unit;fuzz" TIMEOUT 120)
endforeach()
