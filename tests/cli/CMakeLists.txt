# cli/: the interceptsim command end to end.
add_executable(test_cli cli_test.cpp)
target_link_libraries(test_cli PRIVATE isim_base GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE ISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISIM_CLI="$<TARGET_FILE:interceptsim>" ISIM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/scenarios/data")
add_dependencies(test_cli interceptsim)
gtest_discover_tests(test_cli PROPERTIES LABELS integration)

# Every shipped scenario is also a short smoke test (conventions #12): loaded, validated and flown
# for its first 0.5 s (fly --duration; the camera, sensor and renderer run), failing on a run
# error (fly exits 1) as on bad input (2). The policies fly whole in the regression and
# closed-loop tests.
file(GLOB ISIM_SHIPPED_SCENARIOS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(scn ${ISIM_SHIPPED_SCENARIOS})
  get_filename_component(name ${scn} NAME_WE)
  add_test(NAME smoke_${name}
    COMMAND interceptsim fly ${scn} --duration 0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_${name})
  set_tests_properties(smoke_${name} PROPERTIES LABELS smoke TIMEOUT 60)
endforeach()

# Videos (issue 7): fly the paper scenario with --video, then ffprobe both files.
set(_vid ${CMAKE_CURRENT_BINARY_DIR}/video_paper)
add_test(NAME video.FlyWritesVideos
  COMMAND interceptsim fly ${PROJECT_SOURCE_DIR}/scenarios/paper_balloon_15ms.yaml --out ${_vid} --video ${_vid}/run.mp4)
add_test(NAME video.H264FrameCountAndSize
  COMMAND ${ISIM_VENV_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/check_video.py ${_vid} ${_vid}/run.mp4 10 1280 720 960 540)
set_tests_properties(video.FlyWritesVideos PROPERTIES LABELS integration FIXTURES_SETUP video_paper TIMEOUT 300)
set_tests_properties(video.H264FrameCountAndSize PROPERTIES LABELS integration FIXTURES_REQUIRED video_paper)
add_test(NAME video.RejectsNonMp4Name
  COMMAND sh ${PROJECT_SOURCE_DIR}/tests/policy/expect_exit.sh 2 "--video .*must name a .mp4 file"
          $<TARGET_FILE:interceptsim> fly ${PROJECT_SOURCE_DIR}/scenarios/paper_balloon_15ms.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/video_bad --video ${CMAKE_CURRENT_BINARY_DIR}/video_bad/run.avi)
set_tests_properties(video.RejectsNonMp4Name PROPERTIES LABELS integration)


# Start-up (issue 21): which heavy libraries each command links and loads.
set(_core "")
if(TARGET isim_python_core)
  set(_core $<TARGET_FILE:isim_python_core>)
endif()
add_test(NAME startup.CommandsLoadOnlyWhatTheyUse
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:interceptsim> -DCORE=${_core} -DSOURCE=${PROJECT_SOURCE_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/startup -P ${CMAKE_CURRENT_SOURCE_DIR}/startup_libraries_test.cmake)
set_tests_properties(startup.CommandsLoadOnlyWhatTheyUse PROPERTIES LABELS integration TIMEOUT 300)
