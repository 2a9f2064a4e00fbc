"""isim_reports.perception_benchmark against synthetic arms with known answers.

A vehicle flies north at 10 m/s at a fixed balloon while yawing at a constant rate; the policy
ticks at 30 Hz, the camera runs at 10 Hz. Every fifth camera frame has no report, the frame
after it a report 0.05 off the truth (a false report), the others the true gimbal-frame
direction. The expected counts per distance band, the precision and the first correct report
follow from that construction (computed here from the straight-line geometry, not by the
module's code)."""

import csv
import json
import math
import os
import subprocess
import sys

import pytest

from isim_reports import perception_benchmark as pb

YAW0_DEG, OMEGA, RATE, TICK = 30.0, 0.05, 10.0, 1.0 / 30.0
TARGET = (110.0, 4.0, -12.0)


def _geometry(t):
    """Vehicle position, yaw and the balloon's true p_bar at time t (policy start t = 1)."""
    p = (10.0 * (t - 1.0), 0.0, -10.0)
    yaw = math.radians(YAW0_DEG) + OMEGA * (t - 1.0)
    rn, re, rd = (TARGET[i] - p[i] for i in range(3))
    gz = math.cos(yaw) * rn + math.sin(yaw) * re
    gx = -math.sin(yaw) * rn + math.cos(yaw) * re
    return p, yaw, (gx / gz, rd / gz), math.sqrt(rn * rn + re * re + rd * rd)


def _write_arm(folder, runs=2, hits=1, radius=0.2, traces=True, coasted=False):
    os.makedirs(os.path.join(folder, "traces"), exist_ok=True)
    with open(os.path.join(folder, "scenario.resolved.yaml"), "w") as f:
        f.write("name: t\ninitial:\n  position_ned_m: [0, 0, -10]\n  attitude_rpy_deg: [0, 0, %g]\n"
                "camera:\n  width_px: 1280\n  rate_hz: %g\n" % (YAW0_DEG, RATE))
    with open(os.path.join(folder, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "cell", "termination", "hit", "miss_distance_m", "impact_h_m", "impact_v_m",
                    "detection_dropouts", "target.radius_m"])
        for r in range(runs):
            w.writerow([r, 0, "hit" if r < hits else "passed", int(r < hits), 0.05 if r < hits else 3.0,
                        0.03, 0.04, 20, radius])
    expected = {"frames": {}, "correct": {}, "reported": 0, "first": None, "coasted": 0}
    if not traces:
        return expected
    cols = list(pb.campaign_data.TRACE_COLUMNS) + (["target_coasted"] if coasted else [])
    for r in range(runs):
        with open(os.path.join(folder, "traces", "run_%05d.csv" % r), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for k in range(300):  # 10 s of ticks from t = 1
                t = 1.0 + k * TICK
                p, _, pbar, dist = _geometry(t)
                j = int(math.floor(t * RATE + 1e-9))
                valid = j % 5 != 0
                off = 0.05 if j % 5 == 1 else 0.0
                row = {c: 0.0 for c in cols}
                row.update(t_s=t, target_valid=int(valid), p_bar_x=pbar[0] + off, p_bar_y=pbar[1],
                           yaw_rate_radps=OMEGA, p_n_m=p[0], p_e_m=p[1], p_d_m=p[2],
                           target_n_m=TARGET[0], target_e_m=TARGET[1], target_d_m=TARGET[2])
                if coasted:
                    row["target_coasted"] = int(j % 5 == 2)
                w.writerow(["%.12g" % row[c] for c in cols])
                if k == 0 or math.floor((t - TICK) * RATE + 1e-9) != j:  # the frame's first tick
                    band = max(i for i in range(len(pb.BANDS_M) - 1) if pb.BANDS_M[i] <= dist)
                    expected["frames"][band] = expected["frames"].get(band, 0) + 1
                    ok = valid and off == 0.0
                    expected["correct"][band] = expected["correct"].get(band, 0) + int(ok)
                    expected["reported"] += int(valid)
                    expected["coasted"] += int(coasted and j % 5 == 2)
                    if ok and expected["first"] is None:
                        expected["first"] = (t, dist)
    return expected


def test_counts_match_the_construction(tmp_path):
    exp = _write_arm(str(tmp_path / "arm"))  # counts over both runs
    a = pb.arm_figures(str(tmp_path / "arm"))
    assert a["hits"] == 1 and a["valid_runs"] == 2 and a["success_rate"] == 0.5
    lo, hi = a["success_rate_ci95"]
    assert lo < 0.5 < hi
    for band, n in exp["frames"].items():
        assert a["band_frames"][band] == n, band
        assert a["band_correct"][band] == exp["correct"][band], band
    assert sum(a["band_frames"]) == sum(exp["frames"].values()) == 2 * 100  # 10 s at 10 Hz, two runs
    correct = sum(exp["correct"].values())
    assert a["precision"] == pytest.approx(correct / exp["reported"])
    assert a["first_correct_report_t_s"]["median"] == pytest.approx(exp["first"][0])
    assert a["first_correct_report_distance_m"]["median"] == pytest.approx(exp["first"][1])
    assert a["runs_with_a_correct_report"] == 2


def test_coasted_reports_are_counted(tmp_path):
    """A tracker arm's target_coasted frames are counted and named in the table; without the
    column there are none and the table says nothing of them."""
    exp = _write_arm(str(tmp_path / "track"), coasted=True)
    a = pb.arm_figures(str(tmp_path / "track"))
    assert exp["coasted"] > 0 and a["coasted_reports"] == exp["coasted"]
    _write_arm(str(tmp_path / "plain"))
    b = pb.arm_figures(str(tmp_path / "plain"))
    # The column changes nothing else: the same frames are reported and correct.
    assert b["coasted_reports"] == 0 and b["band_correct"] == a["band_correct"]
    assert b["reports"] == a["reports"] and b["precision"] == a["precision"]
    table = pb.table_md([("track", a), ("plain", b)])
    assert "track %d of %d" % (exp["coasted"], exp["reported"]) in table and "plain 0" not in table
    assert "coasted" not in pb.table_md([("plain", b)])


def test_heading_matters(tmp_path):
    """Without the yaw (a wrong initial heading) the true direction is off and nothing is correct."""
    _write_arm(str(tmp_path / "arm"))
    path = tmp_path / "arm" / "scenario.resolved.yaml"
    path.write_text(path.read_text().replace("[0, 0, %g]" % YAW0_DEG, "[0, 0, 0]"))
    a = pb.arm_figures(str(tmp_path / "arm"))
    assert a["precision"] == 0.0 and a["runs_with_a_correct_report"] == 0


def test_cli_writes_table_and_refuses_missing_traces(tmp_path):
    _write_arm(str(tmp_path / "good"))
    _write_arm(str(tmp_path / "bare"), traces=False)
    env = dict(os.environ)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "isim_reports.perception_benchmark", "--out", str(out),
                        "good=%s" % (tmp_path / "good")], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    table = (out / "table.md").read_text()
    assert "| good | 1/2 = 0.50" in table
    doc = json.loads((out / "benchmark.json").read_text())
    assert doc["good"]["hits"] == 1
    assert (out / "recall_by_distance.png").stat().st_size > 1000
    r = subprocess.run([sys.executable, "-m", "isim_reports.perception_benchmark", "--out", str(tmp_path / "out2"),
                        "bare=%s" % (tmp_path / "bare")], capture_output=True, text=True, env=env)
    assert r.returncode == 2
    assert "run_00000.csv: missing" in r.stderr
    assert not (tmp_path / "out2" / "table.md").exists()
