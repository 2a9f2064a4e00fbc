"""The perception benchmark's table and figure, from the campaign folders of its arms (one
`interceptsim batch` folder per sensor, e.g. of scenarios/perception_far_clutter_*.yaml):

    python -m isim_reports.perception_benchmark --out DIR NAME=CAMPAIGN_DIR [NAME=CAMPAIGN_DIR ...]

writes DIR/table.md (success rate with its Wilson interval, CEP, dropouts, time and distance of
the first report, precision), DIR/recall_by_distance.csv and .png, and DIR/benchmark.json.

Everything comes from the loop's own records: runs.csv (outcomes, campaign_summary's
definitions) and each run's policy trace (traces/run_NNNNN.csv, written by batch without
--no-traces). A trace row is one policy tick; it holds the observation the policy saw (p_bar,
target_valid) and the true vehicle and balloon positions. Per camera frame (a change of the
observation, or a new frame time at the camera rate) the report is

  - correct when target_valid and p_bar lies within TOL of the balloon's true gimbal-frame
    direction, TOL = max(tol_px / f, 1.5 r / d) (tol_px, default 8 px at f = 640 px, covers the
    detectors' centre error and the lens distortion they undo; the second term the balloon's
    own angular radius r / d);
  - a false report when target_valid and not correct;
  - a miss when not target_valid.

The true direction needs the heading: the trace's yaw_rate_radps integrated from the initial
yaw of DIR/scenario.resolved.yaml (initial.attitude_rpy_deg[2]). Recall in a distance band is
correct / frames whose true distance lies in the band; precision is correct / (correct + false).
"""

import argparse
import csv
import json
import math
import os
import re
import sys

import numpy as np

from isim_reports import campaign_data, campaign_stats, campaign_summary, results
from isim_reports.campaign_data import ReportInputError

BANDS_M = (0.0, 15.0, 30.0, 60.0, 90.0, 120.0, 160.0)


def _band_name(lo, hi):
    return "%g-%g m" % (lo, hi)


def initial_yaw_rad(folder):
    """initial.attitude_rpy_deg[2] of DIR/scenario.resolved.yaml, in radians."""
    path = os.path.join(folder, "scenario.resolved.yaml")
    text = campaign_data.read_text(path)
    m = re.search(r"^initial:\n(?:  .*\n)*?  attitude_rpy_deg: \[([^\]]*)\]", text, re.M)
    if m is None:
        raise ReportInputError(path, "no initial.attitude_rpy_deg")
    parts = [p.strip() for p in m.group(1).split(",")]
    if len(parts) != 3:
        raise ReportInputError(path, "initial.attitude_rpy_deg needs three values")
    return math.radians(float(parts[2]))


def camera_rate_hz(folder):
    """camera.rate_hz of DIR/scenario.resolved.yaml."""
    path = os.path.join(folder, "scenario.resolved.yaml")
    m = re.search(r"^camera:\n(?:  .*\n)*?  rate_hz: ([^\s]+)", campaign_data.read_text(path), re.M)
    if m is None:
        raise ReportInputError(path, "no camera.rate_hz")
    return float(m.group(1))


def frames_of(trace, yaw0_rad, radius_m, rate_hz, tol_px=8.0, f_px=640.0):
    """Per camera frame of one trace: (t, distance, reported, correct, coasted) arrays; coasted
    (the report was the tracker's prediction) is all False in a trace without target_coasted.

    The policy ticks faster than the camera: a frame starts at every tick whose time crosses a
    multiple of the camera period (the loop's frames are at k / rate_hz)."""
    t = trace["t_s"]
    if t.size == 0:
        return (np.zeros(0),) * 5
    # Heading: yaw rate integrated over the ticks (trapezoid), from the initial yaw.
    wy = trace["yaw_rate_radps"]
    yaw = yaw0_rad + np.concatenate([[0.0], np.cumsum(0.5 * (wy[1:] + wy[:-1]) * np.diff(t))])
    frame = np.floor(t * rate_hz + 1e-9)
    first = np.concatenate([[True], frame[1:] != frame[:-1]])
    idx = np.nonzero(first)[0]
    rel_n = trace["target_n_m"][idx] - trace["p_n_m"][idx]
    rel_e = trace["target_e_m"][idx] - trace["p_e_m"][idx]
    rel_d = trace["target_d_m"][idx] - trace["p_d_m"][idx]
    c, s = np.cos(yaw[idx]), np.sin(yaw[idx])
    g_z = c * rel_n + s * rel_e          # forward
    g_x = -s * rel_n + c * rel_e         # right
    g_y = rel_d                          # down
    dist = np.sqrt(rel_n ** 2 + rel_e ** 2 + rel_d ** 2)
    reported = trace["target_valid"][idx] == 1
    with np.errstate(divide="ignore", invalid="ignore"):
        err = np.hypot(trace["p_bar_x"][idx] - g_x / g_z, trace["p_bar_y"][idx] - g_y / g_z)
        tol = np.maximum(tol_px / f_px, 1.5 * radius_m / dist)
    correct = reported & (g_z > 0) & (err <= tol)
    coasted = reported & (trace["target_coasted"][idx] == 1) if "target_coasted" in trace else np.zeros(idx.size, bool)
    return t[idx], dist, reported, correct, coasted


def arm_figures(folder, tol_px=8.0):
    """One arm's row of the table and its per-band counts."""
    _, _, runs = campaign_data.read_runs(os.path.join(folder, "runs.csv"))
    if not runs:
        raise ReportInputError(os.path.join(folder, "runs.csv"), "no runs")
    out = campaign_summary.recompute(runs)
    yaw0 = initial_yaw_rad(folder)
    rate = camera_rate_hz(folder)
    nb = len(BANDS_M) - 1
    frames, hits, reports, correct_total, coasted_total = np.zeros(nb, int), np.zeros(nb, int), 0, 0, 0
    first_t, first_d, traced = [], [], 0
    for r in runs:
        if campaign_stats.is_run_error(r["termination"]):
            continue
        tr = campaign_data.read_trace(folder, r["run"])
        if tr is None:
            raise ReportInputError(campaign_data.trace_path(folder, r["run"]),
                                   "missing (run the campaign without --no-traces)")
        radius = r["vary"].get("target.radius_m", math.nan)
        if not math.isfinite(radius):
            radius = 0.15
        t, dist, rep, cor, coast = frames_of(tr, yaw0, radius, rate, tol_px)
        traced += 1
        band = np.searchsorted(BANDS_M, dist, side="right") - 1
        ok = (band >= 0) & (band < nb)
        np.add.at(frames, band[ok], 1)
        np.add.at(hits, band[ok], cor[ok].astype(int))
        reports += int(rep.sum())
        correct_total += int(cor.sum())
        coasted_total += int(coast.sum())
        if cor.any():
            k = int(np.argmax(cor))
            first_t.append(float(t[k]))
            first_d.append(float(dist[k]))
    return {
        "runs": out["runs"], "valid_runs": out["valid_runs"], "hits": out["hits"],
        "success_rate": out["success_rate"], "success_rate_ci95": out["success_rate_ci95"],
        "cep_m": out["cep_m"], "detection_dropouts": out["detection_dropouts"],
        "terminations": out["terminations"],
        "runs_with_a_correct_report": len(first_t), "traced_runs": traced,
        "first_correct_report_t_s": campaign_stats.describe(first_t),
        "first_correct_report_distance_m": campaign_stats.describe(first_d),
        "precision": correct_total / reports if reports else None,
        "reports": reports, "coasted_reports": coasted_total,
        "bands_m": [[BANDS_M[i], BANDS_M[i + 1]] for i in range(nb)],
        "band_frames": frames.tolist(), "band_correct": hits.tolist(),
        "band_recall": [h / n if n else None for h, n in zip(hits.tolist(), frames.tolist())],
    }


def _fmt(v, spec="%.2f"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else spec % v


def table_md(arms):
    """The README's table: one row per arm, then recall by distance band."""
    lines = ["| sensor | success (95 % Wilson) | CEP m | dropouts / run (median) | first correct report: t s, distance m (median) | precision |",
             "|---|---|---|---|---|---|"]
    for name, a in arms:
        lo, hi = a["success_rate_ci95"] or (None, None)
        first_t = a["first_correct_report_t_s"] or {}
        first_d = a["first_correct_report_distance_m"] or {}
        drops = a["detection_dropouts"] or {}
        lines.append("| %s | %d/%d = %s (%s-%s) | %s | %s | %s, %s (%d runs) | %s |" % (
            name, a["hits"], a["valid_runs"], _fmt(a["success_rate"]), _fmt(lo), _fmt(hi),
            _fmt(a["cep_m"], "%.3f"), _fmt(drops.get("median"), "%.0f"),
            _fmt(first_t.get("median"), "%.1f"), _fmt(first_d.get("median"), "%.0f"),
            a["runs_with_a_correct_report"], _fmt(a["precision"])))
    coasting = ["%s %d of %d" % (name, a["coasted_reports"], a["reports"]) for name, a in arms
                if a.get("coasted_reports")]
    if coasting:
        lines += ["", "Reports that were the tracker's prediction (coasted): " + "; ".join(coasting) + "."]
    bands = arms[0][1]["bands_m"]
    lines += ["", "Recall by true distance (correct reports / camera frames in the band):", "",
              "| sensor | " + " | ".join(_band_name(lo, hi) for lo, hi in bands) + " |",
              "|---|" + "---|" * len(bands)]
    for name, a in arms:
        cells = ["%s (%d)" % (_fmt(r), n) if n else "-" for r, n in zip(a["band_recall"], a["band_frames"])]
        lines.append("| %s | %s |" % (name, " | ".join(cells)))
    return "\n".join(lines) + "\n"


def write_outputs(out_dir, arms):
    os.makedirs(out_dir, exist_ok=True)
    doc = {name: a for name, a in arms}
    results.write_atomic(os.path.join(out_dir, "benchmark.json"), lambda f: json.dump(doc, f, indent=2))
    results.write_atomic(os.path.join(out_dir, "table.md"), lambda f: f.write(table_md(arms)))

    def recall_csv(f):
        w = csv.writer(f)
        w.writerow(["sensor", "band_lo_m", "band_hi_m", "frames", "correct", "recall"])
        for name, a in arms:
            for (lo, hi), n, k in zip(a["bands_m"], a["band_frames"], a["band_correct"]):
                w.writerow([name, lo, hi, n, k, "%.4f" % (k / n) if n else ""])
    results.write_atomic(os.path.join(out_dir, "recall_by_distance.csv"), recall_csv)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.0, 3.6))
    for name, a in arms:
        mids = [0.5 * (lo + hi) for lo, hi in a["bands_m"]]
        rec = [np.nan if r is None else r for r in a["band_recall"]]
        ax.plot(mids, rec, marker="o", label=name)
    ax.set_xlabel("true distance to the balloon, m (band centres)")
    ax.set_ylabel("recall (correct reports / frames)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Recall along the approach, from the loop's own detections")
    fig.tight_layout()
    results.save_figure(fig, os.path.join(out_dir, "recall_by_distance.png"))
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m isim_reports.perception_benchmark",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, help="output folder (table.md, benchmark.json, recall_by_distance.csv/.png)")
    p.add_argument("--tol-px", type=float, default=8.0,
                   help="a report is correct within max(tol_px / 640, 1.5 r / d) of the truth (default 8)")
    p.add_argument("arms", nargs="+", metavar="NAME=CAMPAIGN_DIR")
    a = p.parse_args(argv)
    if not (a.tol_px > 0 and math.isfinite(a.tol_px)):
        p.error("--tol-px must be a positive number")
    arms = []
    try:
        for spec in a.arms:
            name, sep, folder = spec.partition("=")
            if not sep or not name or not folder:
                p.error("'%s': expected NAME=CAMPAIGN_DIR" % spec)
            arms.append((name, arm_figures(folder, a.tol_px)))
        write_outputs(a.out, arms)
    except ReportInputError as e:
        print("perception_benchmark: error: %s" % e, file=sys.stderr)
        return 2
    print(os.path.join(a.out, "table.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
