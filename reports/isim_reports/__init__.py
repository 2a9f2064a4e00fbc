"""InterceptSim reports: plots and summaries drawn from result files (CSV/JSON) only.

The package never imports or runs the simulator. Modules:
  results      -- reading result files (CSV tables, JSON documents), atomic figure saving
  method_maps  -- the paper's method: D-sign maps (verify) and particle trajectories over them

Run a module as a script, e.g. ``python3 -m isim_reports.method_maps verify OUT_DIR``.
"""

__all__ = ["results", "method_maps"]
