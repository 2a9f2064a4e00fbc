# Tests of the campaign report (reports/isim_reports/campaign_report.py), label reports.
# make_campaign.py writes synthetic campaign folders in the formats of `interceptsim batch`
# (runs.csv, summary.json, traces/, videos/index.json with tiny H.264 clips from ffmpeg,
# verify/ and particle/); report_test.py CASE WORK runs one check (see its docstring).
set(_test /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# One full report (2-D sweep with run errors, traces, videos, the method's maps) shared by four checks.
add_test(NAME reports.SyntheticCampaignReport COMMAND ${_test} build ${_work})
set_tests_properties(reports.SyntheticCampaignReport PROPERTIES FIXTURES_SETUP reports_full)
set(_names reports.SyntheticCampaignReport)
foreach(case numbers:NumbersMatchRunsCsv errors:RunErrorsListed links:EveryLinkResolves chromium:HeadlessChromiumLoadsReport)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 arg)
  list(GET parts 1 name)
  add_test(NAME reports.${name} COMMAND ${_test} ${arg} ${_work})
  set_tests_properties(reports.${name} PROPERTIES FIXTURES_REQUIRED reports_full)
  list(APPEND _names reports.${name})
endforeach()
# Without chromium the headless check is skipped (exit 77), not passed.
set_tests_properties(reports.HeadlessChromiumLoadsReport PROPERTIES SKIP_RETURN_CODE 77)

foreach(case mismatch:SummaryMismatchIsFlagged grids:GridSweepShapes allerrors:AllRunsErroredRenders
             legacy:OlderSummaryJsonAccepted badinput:BadInputExits2)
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

# End to end on the shipped paper scenario: a 12-run campaign with its three videos, the
# method's verify/particle outputs, the report, then every check of e2e_check.py.
if(TARGET interceptsim)
  set(_e2e ${CMAKE_CURRENT_BINARY_DIR}/e2e/paper)
  add_test(NAME reports.e2e.PaperCampaignReport
    COMMAND sh -c "rm -rf '${_e2e}' && \"$1\" batch '${PROJECT_SOURCE_DIR}/scenarios/paper_balloon_15ms.yaml' --runs 12 --out '${_e2e}' --videos 3 --no-progress && \"$1\" verify '${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json' --out '${_e2e}/verify' && \"$1\" particle '${PROJECT_SOURCE_DIR}/policy/networks/paper_ibvs.json' --out '${_e2e}/particle' && \"$1\" report '${_e2e}'"
            sh $<TARGET_FILE:interceptsim>)
  add_test(NAME reports.e2e.LinksNumbersVideosChromium COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e_check.py ${_e2e})
  set_tests_properties(reports.e2e.PaperCampaignReport PROPERTIES LABELS reports FIXTURES_SETUP reports_e2e TIMEOUT 300)
  set_tests_properties(reports.e2e.LinksNumbersVideosChromium PROPERTIES LABELS reports FIXTURES_REQUIRED reports_e2e
                       TIMEOUT 180 SKIP_RETURN_CODE 77)
endif()
