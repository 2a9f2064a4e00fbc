# Tests of the campaign report (reports/isim_reports/campaign_report.py), label reports.
# make_campaign.py writes synthetic campaign folders in the formats of `interceptsim batch`
# (runs.csv, summary.json, traces/, videos/index.json with tiny H.264 clips from ffmpeg,
# verify/ and particle/); report_test.py CASE WORK runs one check (see its docstring).
set(_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# One full report (2-D sweep, traces, videos, the method's maps) shared by three checks.
add_test(NAME reports.SyntheticCampaignReport COMMAND ${_test} build ${_work})
set_tests_properties(reports.SyntheticCampaignReport PROPERTIES FIXTURES_SETUP reports_full)
set(_names reports.SyntheticCampaignReport)
foreach(case numbers:NumbersMatchRunsCsv links:EveryLinkResolves chromium:HeadlessChromiumLoadsReport)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 arg)
  list(GET parts 1 name)
  add_test(NAME reports.${name} COMMAND ${_test} ${arg} ${_work})
  set_tests_properties(reports.${name} PROPERTIES FIXTURES_REQUIRED reports_full)
  list(APPEND _names reports.${name})
endforeach()
# Without chromium the headless check is skipped (exit 77), not passed.
set_tests_properties(reports.HeadlessChromiumLoadsReport PROPERTIES SKIP_RETURN_CODE 77)

foreach(case mismatch:SummaryMismatchIsFlagged grids:GridSweepShapes badinput:BadInputExits2)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 arg)
  list(GET parts 1 name)
  add_test(NAME reports.${name} COMMAND ${_test} ${arg} ${_work})
  list(APPEND _names reports.${name})
endforeach()

# The CLI wrapper: `interceptsim report` prints the path; bad input exits 2 naming the file.
if(TARGET interceptsim)
  add_test(NAME reports.cli.ReportCommand COMMAND ${_test} cli ${_work} --cli $<TARGET_FILE:interceptsim>)
  list(APPEND _names reports.cli.ReportCommand)
endif()
set_tests_properties(${_names} PROPERTIES LABELS reports TIMEOUT 60)
