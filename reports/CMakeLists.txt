# reports/: a Python package (matplotlib) that reads result files only: isim_reports/.
# Run with /usr/bin/python3 and PYTHONPATH=<source>/reports, e.g.
#   python3 -m isim_reports.method_maps verify OUT_DIR
# (the CLI's verify/particle commands do this). Its tests live under tests/ (tests/policy for
# method_maps).
