"""The campaign report: DIR/report.html with its figures under DIR/report/.

  python3 -m isim_reports.campaign_report DIR [--run best|median|worst|N ...] [--method MDIR ...]

Reads only the result files of `interceptsim batch` in DIR (runs.csv, summary.json,
scenario.resolved.yaml, traces/, videos/index.json, verify/, particle/, certify/) and the --method
folders.
The summary numbers are recomputed from runs.csv (campaign_stats, the definitions of
summary.json) and checked against summary.json; a difference is shown in the report. Run errors
(run_error, integrator_failure, non_finite_state) are listed in their own section and left out
of the success rate, the statistics and their figures (valid runs only).
Nothing is written until every input has been read: the figures go to a temporary folder that
replaces DIR/report/ whole, and report.html is renamed into place.
Exit status: 0 ok, 2 unusable input (the message names the file), 3 matplotlib/jinja2 missing.
"""

import argparse
import os
import shutil
import sys
import tempfile

try:
    import matplotlib

    matplotlib.use("Agg")
    import jinja2  # noqa: F401  (used by report_output; checked here for the message)
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.stderr.write("isim_reports: the report needs matplotlib and jinja2 for %s (%s); Debian: "
                     "apt-get install python3-matplotlib python3-jinja2\n" % (sys.executable, e))
    sys.exit(3)

from isim_reports import campaign_data as data  # noqa: E402
from isim_reports import campaign_figures, campaign_stats, method_maps, report_output, run_figures  # noqa: E402
from isim_reports.campaign_data import ReportInputError  # noqa: E402
from isim_reports.campaign_summary import cell_table, cross_check, fmt, recompute, run_error_table, summary_rows  # noqa: E402
from isim_reports.report_output import FIG_DIR  # noqa: E402

# Traces read for the p̄ bundle at most (evenly spaced over the runs).
MAX_BUNDLE_TRACES = 2000


def parse_args(argv):
    p = argparse.ArgumentParser(prog="python3 -m isim_reports.campaign_report",
                                description="HTML report of an `interceptsim batch` campaign folder")
    p.add_argument("dir", help="campaign folder (runs.csv, summary.json, ...)")
    p.add_argument("--run", action="append", nargs="+", default=[], metavar="RUN",
                   help="extra per-run figures: best, median, worst or a run index (repeatable)")
    p.add_argument("--method", action="append", default=[], metavar="MDIR",
                   help="a verify/particle/certify output folder to draw the method's maps from")
    p.add_argument("--quiet", action="store_true", help="do not print the path of report.html")
    return p.parse_args(argv)


class FigureSet:
    """Figures drawn into the temporary report folder; entries for the template."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.count = 0

    def draw(self, name, title, caption, fn, *args, wide=False):
        """fn(*args, path) draws the PNG (returns False when there is nothing to draw)."""
        path = os.path.join(self.tmp, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        made = fn(*args, path)
        if made:
            self.count += 1
        return {"src": FIG_DIR + "/" + name if made else None, "title": title, "caption": caption,
                "wide": wide, "missing": None if made else "nothing to draw (no data in runs.csv/traces)"}


def campaign_section(figs, runs, summary, mine, dims, cell_values, bundle, total):
    r = summary["hit_radius_m"]
    # The statistics' runs: run errors are no outcome (campaign_stats.is_run_error).
    valid = [x for x in runs if not campaign_stats.is_run_error(x["termination"])]
    out = [
        figs.draw("miss_histogram.png", "Miss distance", "Histogram of the closest-approach distance of the "
                  "valid runs, hits and misses stacked; dashed: hit radius.", campaign_figures.miss_histogram, valid, r),
        figs.draw("miss_cdf.png", "Miss distance CDF", "Fraction of valid runs with a miss distance up to d; "
                  "median and p95 marked (same quantile definition as summary.json).",
                  campaign_figures.miss_cdf, valid, r),
        figs.draw("impact_points.png", "Impact points", "Closest-approach offset of the valid runs in the target "
                  "plane (normal to the relative velocity); solid circle: hit radius, dashed: CEP.",
                  campaign_figures.impact_points, valid, r, mine["cep_m"]),
    ]
    if len(mine["cells"]) > 1 or len(cell_values) > 1:
        out.append(figs.draw("success_by_cell.png", "Success rate per sweep cell",
                             "Hits over each cell's valid runs. Grid sweep dimensions: %s."
                             % (", ".join(dims) or "unknown (summary.json has no cells)"),
                             campaign_figures.cell_success, runs, dims, cell_values, wide=len(dims) == 3))
    out += [
        figs.draw("pbar_bundle.png", "Image error vs time", "p̄_x, p̄_y of every traced run (grey) "
                  "and the median over runs (red); policy ticks without a valid target are left out.",
                  campaign_figures.pbar_bundle, bundle, total),
        figs.draw("time_to_closest.png", "Time to closest approach", "Simulation time of the closest approach "
                  "(valid runs).", campaign_figures.time_to_closest, valid),
        figs.draw("terminations.png", "Termination reasons", "How the runs ended (every run; run errors grey).",
                  campaign_figures.terminations, mine["terminations"]),
    ]
    return out


RUN_FIELDS = (("termination", "termination", ""), ("miss_distance_m", "miss distance", "m"),
              ("time_to_closest_s", "time of closest approach", "s"),
              ("speed_at_closest_mps", "speed at closest approach", "m/s"),
              ("impact_h_m", "impact offset, horizontal", "m"), ("impact_v_m", "impact offset, vertical (down)", "m"),
              ("image_error_at_closest", "|p̄| at closest approach", ""),
              ("convergence_time_s", "convergence time (|p̄| < 0.05, from policy start)", "s"),
              ("steady_image_error", "mean |p̄| after convergence", ""),
              ("lyapunov_violation_fraction", "ticks with D_x + D_y > 0", ""),
              ("peak_lateral_accel_mps2", "peak lateral acceleration", "m/s²"),
              ("detection_dropouts", "detection dropouts (frames)", ""), ("t_end_s", "end time", "s"),
              ("max_tilt_deg", "max tilt", "deg"), ("seed", "run seed", ""), ("message", "message", ""))


def run_section(figs, label, rec, trace, folder):
    fields = []
    for key, name, unit in RUN_FIELDS:
        v = rec.get(key)
        if isinstance(v, str):
            if v:
                fields.append((name, v))
        elif v is not None:
            fields.append((name, fmt(v, unit)))
    fields += [(path, fmt(v)) for path, v in rec["vary"].items()]
    stem = "run_%05d" % rec["run"]
    entry = {"label": label, "run": rec["run"], "title": run_figures.run_title(label, rec), "fields": fields,
             "figures": [], "note": None}
    if trace is None:
        entry["note"] = "no trace for this run (%s absent: batch --no-traces, or the run failed before the policy started)" % (
            os.path.relpath(data.trace_path(folder, rec["run"]), folder))
        return entry
    entry["figures"] = [
        figs.draw(stem + "_velocity.png", "Commanded vs actual velocity",
                  "Gimbal frame (x right, y down, z forward) and yaw rate; dotted: closest approach.",
                  run_figures.velocity, trace, label, rec),
        figs.draw(stem + "_image.png", "Bounding box and image error",
                  "Box area and p̄ at each policy tick; grey: no valid target.", run_figures.image, trace, label, rec),
        figs.draw(stem + "_trajectory.png", "Trajectory", "Top and side views coloured by speed; star: "
                  "target at closest approach.", run_figures.trajectory, trace, label, rec, wide=True),
    ]
    return entry


def method_section(figs, sources, folder):
    out = []
    used = set()
    for kind, src in sources:
        sub = kind
        i = 2
        while sub in used:
            sub, i = "%s_%d" % (kind, i), i + 1
        used.add(sub)
        os.makedirs(os.path.join(figs.tmp, sub), exist_ok=True)
        try:
            if kind == "verify":
                method_maps.plot_verify(src, os.path.join(figs.tmp, sub))
                names = [("verify_maps.png", "D-sign maps at the reference slice (the paper's figure)"),
                         ("verify_all_maps.png", "every configured D map")]
            elif kind == "certify":
                method_maps.plot_certify(src, os.path.join(figs.tmp, sub))
                names = [("certify_maps.png", "the certificate: proven safe, proven violating and undecided boxes "
                                              "over the whole RoI, cut by verify's slices")]
            else:
                method_maps.plot_particle(src, os.path.join(figs.tmp, sub))
                names = [("particle_trajectories.png", "particle trajectories over the D maps, true and fixed c_z")]
        except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
            raise ReportInputError(src, "%s output unusable (%s: %s)" % (kind, type(e).__name__, e))
        for name, title in names:
            figs.count += 1
            out.append({"src": "%s/%s/%s" % (FIG_DIR, sub, name), "title": title, "wide": True, "missing": None,
                        "caption": "from %s" % os.path.relpath(os.path.abspath(src), os.path.abspath(folder))})
    return out


def build(args):
    folder = args.dir
    if not os.path.isdir(folder):
        raise ReportInputError(folder, "no such campaign folder")
    runs_csv = os.path.join(folder, "runs.csv")
    _, varied, runs = data.read_runs(runs_csv)
    summary = data.read_summary(os.path.join(folder, "summary.json"))
    requests = [r for group in args.run for r in group]
    chosen = data.select_runs(runs, requests, runs_csv)
    for label, rec in chosen:
        if label.startswith("run ") and not os.path.isfile(data.trace_path(folder, rec["run"])):
            raise ReportInputError(data.trace_path(folder, rec["run"]), "--run %d: no trace for this run" % rec["run"])
    stride = max(1, -(-len(runs) // MAX_BUNDLE_TRACES))
    bundle_ids = [r["run"] for r in runs[::stride]]
    traces = {i: data.read_trace(folder, i) for i in sorted(set(bundle_ids) | {r["run"] for _, r in chosen})}
    videos = data.read_videos(folder)
    sources = data.method_sources(folder, args.method)
    scenario_yaml = data.read_text(os.path.join(folder, "scenario.resolved.yaml"))
    dims, cell_values = data.grid_of(summary, varied)
    mine = recompute(runs)
    warnings = cross_check(mine, summary)
    missing_videos = [(v, name, view["src"]) for v in (videos or []) for name, view in v["views"] if not view["exists"]]
    warnings += ["videos/index.json names %s (%s view of run %d), which is missing or empty"
                 % (src, name, v["run"]) for v, name, src in missing_videos]

    tmp = tempfile.mkdtemp(prefix=".report-new-", dir=folder)
    try:
        figs = FigureSet(tmp)
        bundle = [(i, traces[i]) for i in bundle_ids]
        context = {
            "title": "Campaign report: %s" % (summary.get("scenario") or os.path.basename(os.path.abspath(folder))),
            "folder": os.path.abspath(folder),
            "summary_rows": summary_rows(mine, summary),
            "warnings": warnings,
            "run_errors": run_error_table(mine, summary),
            "campaign_figures": campaign_section(figs, runs, summary, mine, dims, cell_values, bundle, len(runs)),
            "cells": cell_table(mine, dims, cell_values),
            "dims": dims,
            "runs_section": [run_section(figs, label, rec, traces.get(rec["run"]), folder) for label, rec in chosen],
            "videos": videos,
            "method": method_section(figs, sources, folder),
            "scenario_yaml": scenario_yaml,
            "traced": sum(1 for i in bundle_ids if traces.get(i) is not None),
        }
        context["figure_count"] = figs.count
        path = report_output.install(tmp, folder, report_output.render(context))
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    for w in warnings:
        sys.stderr.write("isim_reports.campaign_report: warning: %s\n" % w)
    return path


def main(argv):
    args = parse_args(argv)
    try:
        path = build(args)
    except ReportInputError as e:
        sys.stderr.write("isim_reports.campaign_report: error: %s\n" % e)
        return 2
    except OSError as e:
        sys.stderr.write("isim_reports.campaign_report: cannot write the report into %s: %s\n" % (args.dir, e))
        return 1
    if not args.quiet:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
