# reports/: a Python package (matplotlib, jinja2) that reads result files only: isim_reports/.
# Run with /usr/bin/python3 and PYTHONPATH=<source>/reports, e.g.
#   python3 -m isim_reports.method_maps verify OUT_DIR
#   python3 -m isim_reports.campaign_report CAMPAIGN_DIR
# (the CLI's verify/particle/report commands do this). Its tests live under tests/ (tests/policy
# for method_maps, tests/reports for the campaign report).
