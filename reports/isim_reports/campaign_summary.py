"""The report's numbers: summary.json's statistics recomputed from the runs.csv rows (with the
definitions of campaign/src/campaign_summary.cpp and campaign/src/statistics.cpp, see campaign_stats), the cross-check against
summary.json, and the rows of the summary and sweep-cell tables.
"""

import math
import os
import subprocess

from isim_reports import campaign_stats


def recompute(runs):
    """summary.json's numbers, from the runs.csv rows."""
    n = len(runs)
    k = sum(1 for r in runs if r["hit"])
    radial = [math.hypot(r["impact_h_m"], r["impact_v_m"]) for r in runs
              if math.isfinite(r["impact_h_m"]) and math.isfinite(r["impact_v_m"])]
    terms = {}
    cells = {}
    for r in runs:
        terms[r["termination"]] = terms.get(r["termination"], 0) + 1
        cn, ck = cells.get(r["cell"], (0, 0))
        cells[r["cell"]] = (cn + 1, ck + int(r["hit"]))
    return {"runs": n, "hits": k, "success_rate": k / n if n else 0.0,
            "success_rate_ci95": list(campaign_stats.wilson(k, n)),
            "miss_distance_m": campaign_stats.describe([r["miss_distance_m"] for r in runs]),
            "cep_m": campaign_stats.quantile(radial, 0.5) if radial else None,
            "impact_points": len(radial),
            "time_to_closest_s": campaign_stats.describe([r["time_to_closest_s"] for r in runs]),
            "speed_at_closest_mps": campaign_stats.describe([r["speed_at_closest_mps"] for r in runs]),
            "terminations": terms, "cells": cells}


def cross_check(mine, summary):
    """Differences between the recomputed numbers and summary.json, as sentences."""
    out = []

    def cmp(name, a, b):
        if isinstance(b, (int, float)) or b is None:
            if not campaign_stats.close(a, b):
                out.append("%s: runs.csv gives %s, summary.json says %s" % (name, a, b))

    for key in ("runs", "hits", "success_rate", "cep_m"):
        if key in summary:
            cmp(key, mine[key], summary[key])
    ci = summary.get("success_rate_ci95")
    if isinstance(ci, list) and len(ci) == 2:
        cmp("success_rate_ci95[0]", mine["success_rate_ci95"][0], ci[0])
        cmp("success_rate_ci95[1]", mine["success_rate_ci95"][1], ci[1])
    for group in ("miss_distance_m", "time_to_closest_s", "speed_at_closest_mps"):
        if isinstance(summary.get(group), dict):
            for stat in ("mean", "median", "p95", "max"):
                if stat in summary[group]:
                    cmp("%s.%s" % (group, stat), mine[group][stat], summary[group][stat])
    if isinstance(summary.get("terminations"), dict) and summary["terminations"] != mine["terminations"]:
        out.append("terminations: runs.csv gives %s, summary.json says %s"
                   % (mine["terminations"], summary["terminations"]))
    for c in summary.get("cells", []):
        n, k = mine["cells"].get(c["cell"], (0, 0))
        if (c.get("runs"), c.get("hits")) != (n, k):
            out.append("cell %d: runs.csv has %d/%d hits, summary.json %s/%s"
                       % (c["cell"], k, n, c.get("hits"), c.get("runs")))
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


def summary_rows(mine, summary):
    s = mine
    lo, hi = s["success_rate_ci95"]
    rows = [("runs", "runs", str(s["runs"])), ("hits", "hits", str(s["hits"])),
            ("success_rate", "success rate", "%.4f (%d/%d)" % (s["success_rate"], s["hits"], s["runs"])),
            ("success_rate_ci95", "success rate, 95 % Wilson interval", "%.4f – %.4f" % (lo, hi)),
            ("cep_m", "CEP (median radial impact offset, %d points)" % s["impact_points"], fmt(s["cep_m"], "m")),
            ("hit_radius_m", "hit radius (target + vehicle)", fmt(summary["hit_radius_m"], "m"))]
    for group, name, unit in (("miss_distance_m", "miss distance", "m"),
                              ("time_to_closest_s", "time to closest approach", "s"),
                              ("speed_at_closest_mps", "speed at closest approach", "m/s")):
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
        n, k = mine["cells"].get(c, (0, 0))
        lo, hi = campaign_stats.wilson(k, n)
        rows.append({"cell": c, "values": ["%g" % v for v in cell_values.get(c, (math.nan,) * len(dims))],
                     "runs": n, "hits": k, "rate": "%.3f" % (k / n) if n else "n/a",
                     "ci": "%.3f – %.3f" % (lo, hi) if n else "n/a"})
    return rows
