"""The report's numbers: summary.json's statistics recomputed from the runs.csv rows (with the
definitions of campaign/src/campaign_summary.cpp and campaign/src/statistics.cpp, see campaign_stats), the cross-check against
summary.json, and the rows of the summary, sweep-cell and run-error tables.

Run errors (campaign_stats.is_run_error: run_error, integrator_failure, non_finite_state) are
counted (runs, run errors, terminations) but are not outcomes: hits, the success rate and its
Wilson interval are over the valid runs (runs - run errors), and the miss distance, CEP, time
and speed statistics come from the valid runs only. A summary.json without "valid_runs" was
written before that definition; its hits, rates and statistics are checked against the same
numbers over every row, as it computed them.
"""

import math
import os
import subprocess

from isim_reports import campaign_stats

# Run errors listed one by one in the report (all of them are in runs.csv).
MAX_LISTED_RUN_ERRORS = 1000


def _outcomes(rows):
    """Hits, success rate (None without rows), Wilson interval (None without rows), the
    statistics and the hits per cell of `rows`."""
    n = len(rows)
    k = sum(1 for r in rows if r["hit"])
    radial = [math.hypot(r["impact_h_m"], r["impact_v_m"]) for r in rows
              if math.isfinite(r["impact_h_m"]) and math.isfinite(r["impact_v_m"])]
    cell_hits = {}
    for r in rows:
        cell_hits[r["cell"]] = cell_hits.get(r["cell"], 0) + int(r["hit"])
    return {"hits": k, "success_rate": k / n if n else None,
            "success_rate_ci95": list(campaign_stats.wilson(k, n)) if n else None,
            "miss_distance_m": campaign_stats.describe([r["miss_distance_m"] for r in rows]),
            "cep_m": campaign_stats.quantile(radial, 0.5) if radial else None,
            "impact_points": len(radial),
            "time_to_closest_s": campaign_stats.describe([r["time_to_closest_s"] for r in rows]),
            "speed_at_closest_mps": campaign_stats.describe([r["speed_at_closest_mps"] for r in rows]),
            "detection_dropouts": campaign_stats.describe([r["detection_dropouts"] for r in rows]),
            "cell_hits": cell_hits}


def recompute(runs):
    """summary.json's numbers, from the runs.csv rows (outcomes over the valid runs; "all_rows":
    the same over every row, the definition of a summary.json without "valid_runs")."""
    valid = [r for r in runs if not campaign_stats.is_run_error(r["termination"])]
    errors = [r for r in runs if campaign_stats.is_run_error(r["termination"])]
    out = _outcomes(valid)
    terms = {}
    cells = {}
    for r in runs:
        terms[r["termination"]] = terms.get(r["termination"], 0) + 1
        cn, cv = cells.get(r["cell"], (0, 0))
        cells[r["cell"]] = (cn + 1, cv + int(not campaign_stats.is_run_error(r["termination"])))
    out.update({"runs": len(runs), "valid_runs": len(valid), "run_errors": len(errors),
                "run_error_rows": [{"run": r["run"], "termination": r["termination"], "message": r["message"]}
                                   for r in errors],
                "terminations": terms,
                "cells": {c: (n, v, out["cell_hits"].get(c, 0)) for c, (n, v) in cells.items()},
                "all_rows": _outcomes(runs)})
    return out


def _check_run_error_list(mine, summary, out):
    """summary.json's run_error_list (the first run errors in runs.csv order) and
    run_error_list_complete against the runs.csv rows."""
    listed = summary.get("run_error_list")
    if not isinstance(listed, list):
        return
    have = [(e["run"], e["termination"], e["message"]) for e in mine["run_error_rows"]]
    got = [(e.get("run"), e.get("termination"), e.get("message")) for e in listed]
    for i, (a, b) in enumerate(zip(have, got)):
        if a != b:
            out.append("run_error_list[%d]: runs.csv gives run %s (%s: %s), summary.json says run %s (%s: %s)"
                       % ((i,) + a + b))
            return
    if len(got) > len(have):
        out.append("run_error_list: summary.json lists %d run errors, runs.csv has %d" % (len(got), len(have)))
        return
    complete = summary.get("run_error_list_complete")
    if (complete is True and len(got) != len(have)) or (complete is False and len(got) == len(have)):
        out.append("run_error_list_complete: summary.json says %s with %d of the %d run errors of runs.csv listed"
                   % ("true" if complete else "false", len(got), len(have)))


def cross_check(mine, summary):
    """Differences between the recomputed numbers and summary.json, as sentences. Keys that
    summary.json lacks are not checked."""
    out = []
    # An older summary.json (no valid_runs): hits, rates and statistics over every row.
    ref = mine if "valid_runs" in summary else mine["all_rows"]

    def cmp(name, a, b):
        if isinstance(b, (int, float)) or b is None:
            if not campaign_stats.close(a, b):
                out.append("%s: runs.csv gives %s, summary.json says %s" % (name, a, b))

    for key in ("runs", "valid_runs", "run_errors"):
        if key in summary:
            cmp(key, mine[key], summary[key])
    for key in ("hits", "success_rate", "cep_m"):
        if key in summary:
            cmp(key, ref[key], summary[key])
    ci, my_ci = summary.get("success_rate_ci95"), ref["success_rate_ci95"]
    if isinstance(ci, list) and len(ci) == 2:
        cmp("success_rate_ci95[0]", my_ci[0] if my_ci else None, ci[0])
        cmp("success_rate_ci95[1]", my_ci[1] if my_ci else None, ci[1])
    elif "success_rate_ci95" in summary and ci is None and my_ci is not None:
        out.append("success_rate_ci95: runs.csv gives %s, summary.json says null" % my_ci)
    for group in ("miss_distance_m", "time_to_closest_s", "speed_at_closest_mps", "detection_dropouts"):
        if isinstance(summary.get(group), dict):
            for stat in ("mean", "median", "p95", "max"):
                if stat in summary[group]:
                    cmp("%s.%s" % (group, stat), ref[group][stat], summary[group][stat])
    if isinstance(summary.get("terminations"), dict) and summary["terminations"] != mine["terminations"]:
        out.append("terminations: runs.csv gives %s, summary.json says %s"
                   % (mine["terminations"], summary["terminations"]))
    _check_run_error_list(mine, summary, out)
    for c in summary.get("cells", []):
        n, v, _ = mine["cells"].get(c["cell"], (0, 0, 0))
        k = ref["cell_hits"].get(c["cell"], 0)
        if (c.get("runs"), c.get("hits")) != (n, k):
            out.append("cell %d: runs.csv has %d hits in %d runs, summary.json %s in %s"
                       % (c["cell"], k, n, c.get("hits"), c.get("runs")))
        if "valid_runs" in c and c["valid_runs"] != v:
            out.append("cell %d: runs.csv has %d valid runs, summary.json %s" % (c["cell"], v, c["valid_runs"]))
        if "valid_runs" in c and "success_rate" in c:
            cmp("cell %d success_rate" % c["cell"], k / v if v else None, c["success_rate"])
    return out


def fmt(v, unit="", digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return ("%%.%dg" % digits) % v + (" " + unit if unit else "")


def provenance(summary):
    """(label, text) rows: scenario, scenario file, commit, seed, as far as they are known."""
    rows = []
    if summary.get("scenario") is not None:
        rows.append(("scenario", "scenario", str(summary["scenario"])))
    scen_file = summary.get("scenario_file") or summary.get("scenario_path")
    if scen_file:
        rows.append(("scenario_file", "scenario file", str(scen_file)))
    commit = summary.get("commit") or summary.get("git_commit")
    if commit:
        rows.append(("commit", "commit", str(commit)))
    elif scen_file and os.path.isdir(os.path.dirname(os.path.abspath(str(scen_file)))):
        try:
            got = subprocess.run(["git", "-C", os.path.dirname(os.path.abspath(str(scen_file))), "rev-parse",
                                  "--short", "HEAD"], capture_output=True, text=True, timeout=10)
            if got.returncode == 0 and got.stdout.strip():
                rows.append(("commit", "commit", got.stdout.strip() + " (of the scenario's repository at report time)"))
        except (OSError, subprocess.SubprocessError):
            pass
    if summary.get("seed") is not None:
        rows.append(("seed", "campaign seed", str(summary["seed"])))
    return rows


def _rate(k, n):
    """"0.8125 (13/16)", or n/a without valid runs."""
    return "%.4f (%d/%d)" % (k / n, k, n) if n else "n/a (no valid run)"


def summary_rows(mine, summary):
    s = mine
    ci = s["success_rate_ci95"]
    rows = [("runs", "runs", str(s["runs"])),
            ("valid_runs", "valid runs (runs − run errors)", str(s["valid_runs"])),
            ("run_errors", "run errors (%s: not evaluated, not counted as misses)"
             % ", ".join(campaign_stats.RUN_ERROR_TERMINATIONS), str(s["run_errors"])),
            ("hits", "hits", str(s["hits"])),
            ("success_rate", "success rate (hits / valid runs)", _rate(s["hits"], s["valid_runs"])),
            ("success_rate_ci95", "success rate, 95 % Wilson interval",
             "%.4f – %.4f" % tuple(ci) if ci else "n/a"),
            ("cep_m", "CEP (median radial impact offset, %d points)" % s["impact_points"], fmt(s["cep_m"], "m")),
            ("hit_radius_m", "hit radius (target + vehicle)", fmt(summary["hit_radius_m"], "m"))]
    for group, name, unit in (("miss_distance_m", "miss distance", "m"),
                              ("time_to_closest_s", "time to closest approach", "s"),
                              ("speed_at_closest_mps", "speed at closest approach", "m/s"),
                              ("detection_dropouts", "detection dropouts (frames)", "")):
        g = s[group]
        for stat in ("mean", "median", "p95", "max"):
            rows.append(("%s.%s" % (group, stat), "%s %s (%d runs)" % (name, stat, g["count"]), fmt(g[stat], unit)))
    terms = sorted(s["terminations"].items(), key=lambda kv: (-kv[1], kv[0]))
    rows.append(("terminations", "terminations", ", ".join("%s %d" % kv for kv in terms) or "none"))
    return rows + provenance(summary)


def cell_table(mine, dims, cell_values):
    cells = sorted(set(mine["cells"]) | set(cell_values))
    if len(cells) < 2:
        return []
    rows = []
    for c in cells:
        n, v, k = mine["cells"].get(c, (0, 0, 0))
        lo, hi = campaign_stats.wilson(k, v)
        rows.append({"cell": c, "values": ["%g" % x for x in cell_values.get(c, (math.nan,) * len(dims))],
                     "runs": n, "valid_runs": v, "hits": k, "rate": "%.3f" % (k / v) if v else "n/a",
                     "ci": "%.3f – %.3f" % (lo, hi) if v else "n/a"})
    return rows


def run_error_table(mine, summary):
    """The run errors of runs.csv for the report: None when there is none, else {count, by
    termination, the first MAX_LISTED_RUN_ERRORS rows (run, termination, message), note}."""
    errors = mine["run_error_rows"]
    if not errors:
        return None
    by = {}
    for e in errors:
        by[e["termination"]] = by.get(e["termination"], 0) + 1
    note = None
    if "valid_runs" not in summary:
        note = ("summary.json predates the run-error definition (no valid_runs): its success rate "
                "counts these runs as misses; the numbers here leave them out.")
    return {"count": len(errors), "runs": mine["runs"],
            "by_termination": sorted(by.items(), key=lambda kv: (-kv[1], kv[0])),
            "rows": errors[:MAX_LISTED_RUN_ERRORS], "note": note}
