# Tests of the campaign report (reports/isim_reports/campaign_report.py), label reports.
# make_campaign.py writes synthetic campaign folders in the formats of `interceptsim batch`
# (runs.csv, summary.json, traces/, videos/index.json with tiny H.264 clips from ffmpeg,
# verify/ and particle/); report_test.py holds the checks (see its docstring), pytest run by the
# build venv's python (cmake/Venv.cmake), one ctest per test function.
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
# isim_add_report_test(NAME CASE ENV...): ctest reports.NAME runs report_test.py::test_CASE.
function(isim_add_report_test name case)
  add_test(NAME reports.${name}
           COMMAND ${ISIM_VENV_RUN} -m pytest -q -rs -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py::test_${case})
  set(env ISIM_TEST_WORK=${_work} ${ARGN})
  set_tests_properties(reports.${name} PROPERTIES LABELS reports TIMEOUT 60 ENVIRONMENT "${env}")
endfunction()

# One full report (2-D sweep with run errors, traces, videos, the method's maps) shared by four
# checks: made by the fixture test, taken as made by the others (ISIM_REPORTS_FULL_BUILT=1).
isim_add_report_test(SyntheticCampaignReport build)
set_tests_properties(reports.SyntheticCampaignReport PROPERTIES FIXTURES_SETUP reports_full)
foreach(case numbers:NumbersMatchRunsCsv errors:RunErrorsListed links:EveryLinkResolves chromium:HeadlessChromiumLoadsReport)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 arg)
  list(GET parts 1 name)
  isim_add_report_test(${name} ${arg} ISIM_REPORTS_FULL_BUILT=1)
  set_tests_properties(reports.${name} PROPERTIES FIXTURES_REQUIRED reports_full)
endforeach()
# Without chromium the headless check is skipped (pytest.skip, reported by -rs), not passed.
set_tests_properties(reports.HeadlessChromiumLoadsReport PROPERTIES
                     SKIP_REGULAR_EXPRESSION "SKIPPED \\[1\\] [^\n]*chromium not installed")

foreach(case mismatch:SummaryMismatchIsFlagged grids:GridSweepShapes allerrors:AllRunsErroredRenders
             legacy:OlderSummaryJsonAccepted badinput:BadInputExits2)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 arg)
  list(GET parts 1 name)
  isim_add_report_test(${name} ${arg})
endforeach()

# The CLI wrapper: `interceptsim report` prints the path; bad input exits 2 naming the file.
if(TARGET interceptsim)
  isim_add_report_test(cli.ReportCommand cli ISIM_CLI=$<TARGET_FILE:interceptsim>)
endif()

# End to end on the shipped paper scenario: a 12-run campaign with its three videos, the
# method's verify/particle outputs, the report, then every check of e2e_check.py.
if(TARGET interceptsim)
  set(_e2e ${CMAKE_CURRENT_BINARY_DIR}/e2e/paper)
  add_test(NAME reports.e2e.PaperCampaignReport
    COMMAND sh -c "rm -rf '${_e2e}' && \"$1\" batch '${PROJECT_SOURCE_DIR}/scenarios/paper_balloon_15ms.yaml' --runs 12 --out '${_e2e}' --videos 3 --no-progress && \"$1\" verify '${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json' --out '${_e2e}/verify' && \"$1\" particle '${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json' --out '${_e2e}/particle' && \"$1\" report '${_e2e}'"
            sh $<TARGET_FILE:interceptsim>)
  add_test(NAME reports.e2e.LinksNumbersVideosChromium COMMAND ${ISIM_VENV_RUN} ${CMAKE_CURRENT_SOURCE_DIR}/e2e_check.py ${_e2e})
  set_tests_properties(reports.e2e.PaperCampaignReport PROPERTIES LABELS reports FIXTURES_SETUP reports_e2e TIMEOUT 300)
  set_tests_properties(reports.e2e.LinksNumbersVideosChromium PROPERTIES LABELS reports FIXTURES_REQUIRED reports_e2e
                       TIMEOUT 180 SKIP_RETURN_CODE 77)
endif()

# The perception benchmark's table (reports/isim_reports/perception_benchmark.py) against
# synthetic arms with known counts, and its refusal of a campaign without traces.
foreach(case counts_match_the_construction:CountsMatchTheConstruction heading_matters:HeadingMatters
             coasted_reports_are_counted:CoastedReportsAreCounted
             cli_writes_table_and_refuses_missing_traces:CliWritesTableRefusesMissingTraces)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 fn)
  list(GET parts 1 name)
  add_test(NAME reports.PerceptionBenchmark.${name}
           COMMAND ${ISIM_VENV_RUN} -m pytest -q -rs -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/perception_benchmark_test.py::test_${fn})
  set_tests_properties(reports.PerceptionBenchmark.${name} PROPERTIES LABELS reports TIMEOUT 60)
endforeach()

# isim_reports.results.write_atomic / save_figure: whole or nothing, no temporary left, 0644.
foreach(case replaces_whole_and_is_world_readable:ReplacesWholeWorldReadable
             failed_write_keeps_the_previous_file:FailedWriteKeepsPreviousFile
             save_figure_writes_a_png_readable_by_all:SaveFigurePngReadableByAll)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 fn)
  list(GET parts 1 name)
  add_test(NAME reports.WriteAtomic.${name}
           COMMAND ${ISIM_VENV_RUN} -m pytest -q -rs -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/write_atomic_test.py::test_${fn})
  set_tests_properties(reports.WriteAtomic.${name} PROPERTIES LABELS reports TIMEOUT 60)
endforeach()
