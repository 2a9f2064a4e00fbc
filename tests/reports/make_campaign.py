"""Builds a small synthetic campaign folder with the files `interceptsim batch` writes
(runs.csv, summary.json, scenario.resolved.yaml, traces/run_NNNNN.csv; optionally
videos/index.json with tiny H.264 files, verify/ and particle/ outputs).

The miss distances are fixed by a seeded generator; summary.json is computed here with the
definitions of campaign/src/campaign_summary.cpp and campaign/src/statistics.cpp so that it agrees with runs.csv (unless `corrupt`).
Its quantiles and Wilson interval are the report's own (isim_reports.campaign_stats): this file
only produces data; report_test.py checks the report's numbers against its own computation.

Run errors (terminations run_error, integrator_failure, non_finite_state) are not outcomes:
hits, the success rate and its Wilson interval are over the valid runs, the statistics come
from the valid runs only, summary.json lists them (run_error_list). A policy_error is a valid
miss. `legacy` writes the summary.json of before that definition (no valid_runs, run_errors,
run_error_list; every row counted).
"""

import csv
import itertools
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "reports"))
from isim_reports import campaign_stats  # noqa: E402

HIT_RADIUS_M = 0.45  # target 0.15 + vehicle 0.30
GRIDS = {  # path -> values, first varying slowest (campaign_spec.cpp PlanRun)
    "camera.latency_s": [0.0, 0.1],
    "target.position_ned_m[0]": [30.0, 40.0, 55.0],
    "camera.rate_hz": [10.0, 30.0],
}
UNIFORM = "target.position_ned_m[1]"
RUN_ERRORS = ("run_error", "integrator_failure", "non_finite_state")  # campaign_summary.cpp IsRunError
LISTED_RUN_ERRORS = 100  # campaign_summary.cpp kListedRunErrors
# Run errors put into the campaign by default, at these row indices when it has them:
# (termination, message, whether the row keeps its closest-approach values). An integrator
# failure can end a run after its closest approach was measured; summary.json ignores the values.
DEFAULT_RUN_ERRORS = {
    3: ("run_error", 'scenario for this run: key "camera.rate_hz": expected > 0, got -3 <invalid>', False),
    5: ("integrator_failure", "CVODE error flag -4 (CV_CONV_FAILURE) at t = 3.25 s", True),
    7: ("non_finite_state", "plant state became non-finite", False),
}
HEADER = ("run,cell,seed,termination,hit,miss_distance_m,miss_minus_radii_m,time_to_closest_s,"
          "speed_at_closest_mps,impact_h_m,impact_v_m,image_error_at_closest,convergence_time_s,"
          "steady_image_error,lyapunov_violation_fraction,peak_lateral_accel_mps2,detection_dropouts,"
          "t_end_s,max_tilt_deg").split(",")
TRACE_HEADER = ("t_s,target_valid,p_bar_x,p_bar_y,p_x_px,p_y_px,box_w_px,box_h_px,cmd_v_x_mps,"
                "cmd_v_y_mps,cmd_v_z_mps,cmd_yaw_rate_radps,v_x_mps,v_y_mps,v_z_mps,yaw_rate_radps,"
                "p_n_m,p_e_m,p_d_m,target_n_m,target_e_m,target_d_m,speed_mps,distance_m,c_z_true_m")


def stats(v):
    if not v:
        return {"mean": None, "median": None, "p95": None, "max": None}
    return {"mean": sum(v) / len(v), "median": campaign_stats.quantile(v, 0.5),
            "p95": campaign_stats.quantile(v, 0.95), "max": max(v)}


def num(x):
    return "" if x is None else "%.17g" % x


def write_trace(path, rng, t_cpa, target, miss, dropout=0.05):
    """A plausible policy trace: p̄ converging, velocity ramp to 15 m/s toward the target."""
    t = np.arange(1.0, t_cpa + 1e-9, 1.0 / 30.0)
    s = np.clip((t - 1.0) / 3.0, 0, 1)
    cmd_vz = 15.0 * s
    vz = 15.0 * np.clip((t - 1.15) / 3.0, 0, 1)
    pbx = 0.25 * np.exp(-(t - 1.0) / 1.2) + rng.normal(0, 0.004, t.size)
    pby = -0.12 * np.exp(-(t - 1.0) / 0.9) + rng.normal(0, 0.004, t.size)
    valid = (rng.random(t.size) > dropout).astype(int)
    cmd_vx, cmd_vy = 2.0 * pbx, 2.0 * pby
    vx, vy = np.concatenate([[0], cmd_vx[:-1]]), np.concatenate([[0], cmd_vy[:-1]])
    yaw_cmd = 0.002 * pbx * 640
    yaw = np.concatenate([[0], yaw_cmd[:-1]])
    # Positions: from (0, 0, -10) along the line to the target, ending `miss` beside it.
    p0 = np.array([0.0, 0.0, -10.0])
    end = np.array(target) + np.array([0.0, miss, 0.0])
    frac = np.cumsum(vz) / max(np.sum(vz), 1e-9)
    pos = p0 + np.outer(frac, end - p0)
    dist = np.linalg.norm(np.array(target) - pos, axis=1)
    box = np.clip(640 * 0.3 / np.maximum(dist, 0.5), 1, 720)
    cols = [t, valid, pbx, pby, 640 * pbx, 640 * pby, box, box, cmd_vx, cmd_vy, cmd_vz, yaw_cmd,
            vx, vy, vz, yaw, pos[:, 0], pos[:, 1], pos[:, 2], np.full(t.size, target[0]),
            np.full(t.size, target[1]), np.full(t.size, target[2]), np.hypot(vz, np.hypot(vx, vy)), dist,
            np.maximum(dist, 0.1)]
    with open(path, "w") as f:
        f.write(TRACE_HEADER + "\n")
        for row in zip(*cols):
            f.write(",".join("%.9g" % x for x in row) + "\n")


def build(out, grid_dims=2, runs_per_cell=4, seed=3, traces=True, corrupt=None, run_errors=None, legacy=False):
    """Writes the campaign into `out`; returns the list of run rows (dicts) it wrote.
    run_errors: {row index: (termination, message, keeps values)}, DEFAULT_RUN_ERRORS when
    None (indices past the end ignored), or "all": every run errored (integrator_failure with
    values on even rows, run_error on odd ones)."""
    rng = np.random.default_rng(seed)
    os.makedirs(os.path.join(out, "traces"), exist_ok=True)
    grids = list(GRIDS.items())[:grid_dims]
    cells = list(itertools.product(*[v for _, v in grids])) or [()]
    varied = [p for p, _ in grids] + [UNIFORM]
    rows = []
    for c, values in enumerate(cells):
        for j in range(runs_per_cell):
            i = c * runs_per_cell + j
            y = float(rng.uniform(-6, 6))
            miss = float(abs(rng.normal(0.25, 0.2))) * (1 + c * 0.35)
            ang = float(rng.uniform(0, 2 * math.pi))
            term = "hit" if miss <= HIT_RADIUS_M else "target_passed"
            r = {"run": i, "cell": c, "seed": 1000003 * i + 17, "termination": term, "hit": int(miss <= HIT_RADIUS_M),
                 "miss_distance_m": miss, "time_to_closest_s": 4.5 + float(rng.uniform(0, 1.5)),
                 "speed_at_closest_mps": 15.0 + float(rng.normal(0, 0.3)),
                 "impact_h_m": miss * math.cos(ang), "impact_v_m": miss * math.sin(ang), "message": "",
                 "vary": list(values) + [y]}
            rows.append(r)
    # Special rows: one run that never reached a closest approach (policy error, quoted message),
    # one that ran out of time.
    rows[1].update(termination="policy_error", hit=0, miss_distance_m=None, time_to_closest_s=None,
                   speed_at_closest_mps=None, impact_h_m=None, impact_v_m=None,
                   message='policy returned NaN, "v_x" at t=2.1 s')
    rows[2].update(termination="max_time", hit=0, impact_h_m=None, impact_v_m=None)
    if run_errors == "all":
        run_errors = {i: (("integrator_failure", "CVODE error flag -3, run %d" % i, True) if i % 2 == 0 else
                          ("run_error", "sensor set-up threw: run %d" % i, False)) for i in range(len(rows))}
    elif run_errors is None:
        run_errors = DEFAULT_RUN_ERRORS
    for i, (term, message, keeps) in run_errors.items():
        if i < len(rows):
            rows[i].update(termination=term, hit=0, message=message)
            if not keeps:
                rows[i].update(miss_distance_m=None, time_to_closest_s=None, speed_at_closest_mps=None,
                               impact_h_m=None, impact_v_m=None)
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(HEADER + varied + ["message"])
        for r in rows:
            m = r["miss_distance_m"]
            w.writerow([r["run"], r["cell"], r["seed"], r["termination"], r["hit"], num(m),
                        num(None if m is None else m - HIT_RADIUS_M), num(r["time_to_closest_s"]),
                        num(r["speed_at_closest_mps"]), num(r["impact_h_m"]), num(r["impact_v_m"]),
                        "0.01", "1.5", "0.004", "0.02", "3.1", "2", "6.5", "21.5"]
                       + [num(v) for v in r["vary"]] + [r["message"]])
            if traces and m is not None:
                write_trace(os.path.join(out, "traces", "run_%05d.csv" % r["run"]), rng,
                            r["time_to_closest_s"], (r["vary"][varied.index("target.position_ned_m[0]")]
                                                     if "target.position_ned_m[0]" in varied else 40.0,
                                                     r["vary"][-1], -13.0), m)
    errors = [r for r in rows if r["termination"] in RUN_ERRORS]
    # The outcomes' rows: the valid runs (every row in the summary.json of before run errors).
    valid = rows if legacy else [r for r in rows if r["termination"] not in RUN_ERRORS]
    n, k = len(valid), sum(r["hit"] for r in valid)
    miss = [r["miss_distance_m"] for r in valid if r["miss_distance_m"] is not None]
    radial = [math.hypot(r["impact_h_m"], r["impact_v_m"]) for r in valid if r["impact_h_m"] is not None]
    terms = {}
    for r in rows:
        terms[r["termination"]] = terms.get(r["termination"], 0) + 1
    ci = campaign_stats.wilson(k, n) if n else None  # summary.json: null without valid runs
    summary = {"scenario": "synthetic_sweep", "seed": 11, "runs": len(rows), "hits": k,
               "success_rate": k / n if n else None, "success_rate_ci95": list(ci) if ci else None,
               "miss_distance_m": stats(miss), "cep_m": campaign_stats.quantile(radial, 0.5),
               "hit_radius_m": HIT_RADIUS_M,
               "time_to_closest_s": stats([r["time_to_closest_s"] for r in valid if r["time_to_closest_s"] is not None]),
               "speed_at_closest_mps": stats([r["speed_at_closest_mps"] for r in valid if r["speed_at_closest_mps"] is not None]),
               "terminations": terms}
    if not legacy:
        summary.update({"valid_runs": n, "run_errors": len(errors),
                        "run_error_list": [{"run": r["run"], "termination": r["termination"], "message": r["message"]}
                                           for r in errors[:LISTED_RUN_ERRORS]],
                        "run_error_list_complete": len(errors) <= LISTED_RUN_ERRORS})
    if len(cells) > 1:
        summary["cells"] = []
        for c, values in enumerate(cells):
            cr = [r for r in rows if r["cell"] == c]
            cv = [r for r in valid if r["cell"] == c]
            ck = sum(r["hit"] for r in cv)
            e = {"cell": c, "runs": len(cr), "hits": ck}
            if legacy:
                e["success_rate"] = ck / len(cr)
            else:
                e.update(valid_runs=len(cv), success_rate=ck / len(cv) if cv else None)
            e.update({p: v for (p, _), v in zip(grids, values)})
            summary["cells"].append(e)
    if corrupt:
        corrupt(summary)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, sort_keys=True)
    with open(os.path.join(out, "scenario.resolved.yaml"), "w") as f:
        f.write("name: synthetic_sweep\ndescription: \"synthetic <b>fixture</b> & 'quotes'\"\n"
                "vehicle: {mass_kg: 1.2}\ncampaign:\n  runs: %d\n  seed: 11\n" % runs_per_cell)
    return rows


def make_video(path, seconds=2, size="320x240"):
    subprocess.run(["ffmpeg", "-v", "error", "-y", "-f", "lavfi", "-i", "testsrc=size=%s:rate=10" % size,
                    "-t", str(seconds), "-c:v", "libx264", "-pix_fmt", "yuv420p", path], check=True)


def add_videos(out, rows, labels=("best", "worst")):
    """videos/index.json with one tiny H.264 clip per label (onboard and chase share the file)."""
    os.makedirs(os.path.join(out, "videos"), exist_ok=True)
    ranked = sorted((r for r in rows if r["miss_distance_m"] is not None), key=lambda r: (r["miss_distance_m"], r["run"]))
    pick = {"best": ranked[0], "median": ranked[(len(ranked) - 1) // 2], "worst": ranked[-1]}
    entries = []
    for label in labels:
        run = pick[label]["run"]
        onboard = "videos/run_%05d_%s_onboard.mp4" % (run, label)
        chase = "videos/run_%05d_%s_chase.mp4" % (run, label)
        make_video(os.path.join(out, onboard))
        make_video(os.path.join(out, chase), seconds=3)
        entries.append({"label": label, "run": run, "onboard": onboard, "chase": chase, "fps": 10.0,
                        "frames": 20, "width": 320, "height": 240})
    with open(os.path.join(out, "videos", "index.json"), "w") as f:
        json.dump({"videos": entries}, f, indent=1)
    return entries


def add_method(out):
    """Tiny verify/, particle/ and certify/ folders in the formats of policy/src/method/paper_ibvs.cpp
    and paper_ibvs_certify.cpp."""
    def map_csv(path, pbar):
        with open(path, "w") as f:
            f.write("%s,c_z_m,D,V,v\n" % pbar)
            for cz in np.linspace(0.5, 20, 12):
                for p in np.linspace(-0.4, 0.4, 17):
                    d = -p * p * (1 + 5 / cz) + (0.0004 if abs(p) < 0.03 and p != 0 else 0.0)
                    f.write("%.9g,%.9g,%.9g,%.9g,%.9g\n" % (p, cz, d, 0.5 * p * p, -p))
    v = os.path.join(out, "verify")
    os.makedirs(v, exist_ok=True)
    maps = []
    for ax in ("x", "y"):
        name = "map_%s_1" % ax
        map_csv(os.path.join(v, name + ".csv"), "pbar_" + ax)
        maps.append({"axis": ax, "name": name, "csv": name + ".csv", "pbar": "pbar_" + ax, "v_z_mps": 15.0,
                     "omega_y_radps": 0.0, "pbar_other": 0.0})
    with open(os.path.join(v, "verify.json"), "w") as f:
        json.dump({"maps": maps, "reference": {"v_z_mps": 15.0, "omega_y_radps": 0.0},
                   "violation_fraction": {"x": 0.003, "y": 0.002}, "samples": {"x": 204, "y": 204}}, f)
    p = os.path.join(out, "particle")
    os.makedirs(p, exist_ok=True)
    pmaps, runs = [], []
    for mode in ("true", "fixed"):
        for ax in ("x", "y"):
            name = "map_%s_%s" % (mode, ax)
            map_csv(os.path.join(p, name + ".csv"), "pbar_" + ax)
            pmaps.append({"axis": ax, "c_z_mode": mode, "name": name, "csv": name + ".csv", "pbar": "pbar_" + ax})
        for i in (1, 2):
            csvn = "traj_%s_%d.csv" % (mode, i)
            cz = np.linspace(20, 0.5, 40)
            with open(os.path.join(p, csvn), "w") as f:
                f.write("t_s,c_z_m,pbar_x,pbar_y,v_x_mps,v_y_mps\n")
                for j, c in enumerate(cz):
                    f.write("%g,%g,%g,%g,0,0\n" % (j * 0.05, c, 0.3 * (-1) ** i * c / 20, -0.2 * c / 20))
            runs.append({"index": i, "c_z_mode": mode, "csv": csvn})
    with open(os.path.join(p, "particle.json"), "w") as f:
        json.dump({"maps": pmaps, "runs": runs, "v_z_mps": 15.0, "fixed_c_z_m": 10.0}, f)
    c = os.path.join(out, "certify")
    os.makedirs(c, exist_ok=True)
    cmaps, axes = [], {}
    for ax in ("x", "y"):
        name = "certify_map_%s_1" % ax
        pb = "pbar_" + ax
        with open(os.path.join(c, name + ".csv"), "w") as f:
            f.write("status,%s_lo,%s_hi,c_z_m_lo,c_z_m_hi\n" % (pb, pb))
            f.write("excluded,-0.01,0.01,0.5,50\n")
            for lo, hi, st in ((-1, -0.2, "safe"), (-0.2, -0.01, "violating"), (0.01, 0.3, "undecided"), (0.3, 1, "safe")):
                for cz in ((0.5, 20), (20, 50)):
                    f.write("%s,%g,%g,%g,%g\n" % (st, lo, hi, cz[0], cz[1]))
        cmaps.append({"axis": ax, "name": name, "csv": name + ".csv", "pbar": pb, "v_z_mps": 15.0,
                      "omega_y_radps": 0.0, "pbar_other": 0.0, "safe_area_fraction": 0.75,
                      "violating_area_fraction": 0.1, "undecided_area_fraction": 0.15})
        axes[ax] = {"safe_fraction": 0.75, "violating_fraction": 0.1, "undecided_fraction": 0.15, "epsilon": 0.01}
    with open(os.path.join(c, "certify.json"), "w") as f:
        json.dump({"axes": axes, "maps": cmaps}, f)
