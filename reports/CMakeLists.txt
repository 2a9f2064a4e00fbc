# reports/: a Python package (matplotlib) that reads result files only.
# (Filled by the method and reports issues.)
