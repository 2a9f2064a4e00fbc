# reports/: a Python package (matplotlib, jinja2) that reads result files only: isim_reports/,
# with its pyproject.toml. Installed into the build venv (cmake/Venv.cmake), run e.g. as
#   build/venv/bin/python -m isim_reports.method_maps verify OUT_DIR
#   build/venv/bin/python -m isim_reports.campaign_report CAMPAIGN_DIR
# The CLI's verify/particle/report commands run the data folder's copy instead (the source tree,
# or the installed share/interceptsim/reports): /usr/bin/python3 with PYTHONPATH=<data>/reports
# (cli/reports_plot.cpp). Its tests live under tests/ (tests/policy for method_maps,
# tests/reports for the campaign report).
