"""InterceptSim reports: plots and summaries drawn from result files (CSV/JSON) only.

The package never imports or runs the simulator. Modules:
  results           -- reading result files (CSV tables, JSON documents), atomic figure saving
  method_maps       -- the paper's method: D-sign maps (verify) and particle trajectories over them
  campaign_report   -- the HTML report of a campaign folder (`interceptsim report DIR`), built from
    campaign_data     reading and checking runs.csv, summary.json, traces, videos/index.json
    campaign_stats    run errors, quantile / Wilson / mean-median-p95-max with summary.json's definitions
    campaign_summary  the report's numbers from runs.csv, cross-checked against summary.json
    campaign_figures  campaign figures (miss distance, impact points, sweep cells, p̄ bundle, ...)
    run_figures       per-run figures (velocity response, detection, trajectory views)
    report_output     the jinja2 template (templates/) and the atomic installation of the report
  perception_benchmark -- the perception benchmark's table and recall by distance band, from the
                      campaign folders of its arms (README "Perception benchmark")

Run a module as a script, e.g. ``python3 -m isim_reports.method_maps verify OUT_DIR``.
"""

__all__ = ["results", "method_maps", "campaign_report", "campaign_data", "campaign_stats",
           "campaign_summary", "campaign_figures", "run_figures", "report_output"]
