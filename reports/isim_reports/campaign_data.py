"""Reading and checking a campaign folder (what `interceptsim batch` writes) for the report.

Everything here only reads; a file that cannot be used raises ReportInputError naming it.

  DIR/runs.csv                 one row per run, read by column name (csv module: `message` is quoted)
  DIR/summary.json             the batch's summary (cross-checked against runs.csv by the report;
                               valid_runs, run_errors, run_error_list are checked when present)
  DIR/scenario.resolved.yaml   shown verbatim (optional)
  DIR/traces/run_NNNNN.csv     per-run policy traces (optional: `batch --no-traces`)
  DIR/videos/index.json        rendered videos (optional: `batch --videos K`)
  DIR/verify/, DIR/particle/, DIR/certify/   outputs of `interceptsim verify|particle|certify` (optional)
"""

import csv
import math
import os
import warnings

import numpy as np

from isim_reports import results

# runs.csv columns the report needs, and the other fixed (non-varied) columns it knows.
REQUIRED_RUN_COLUMNS = ("run", "cell", "termination", "hit", "miss_distance_m")
FIXED_RUN_COLUMNS = REQUIRED_RUN_COLUMNS + (
    "seed", "miss_minus_radii_m", "time_to_closest_s", "speed_at_closest_mps", "impact_h_m",
    "impact_v_m", "image_error_at_closest", "convergence_time_s", "steady_image_error",
    "lyapunov_violation_fraction", "peak_lateral_accel_mps2", "detection_dropouts", "t_end_s",
    "max_tilt_deg", "message")
TEXT_RUN_COLUMNS = ("termination", "message", "seed")

TRACE_COLUMNS = (
    "t_s", "target_valid", "p_bar_x", "p_bar_y", "box_w_px", "box_h_px", "cmd_v_x_mps",
    "cmd_v_y_mps", "cmd_v_z_mps", "cmd_yaw_rate_radps", "v_x_mps", "v_y_mps", "v_z_mps",
    "yaw_rate_radps", "p_n_m", "p_e_m", "p_d_m", "target_n_m", "target_e_m", "target_d_m",
    "speed_mps")

# Keys of a summary.json cell that are not grid dimensions.
CELL_KEYS = ("cell", "runs", "valid_runs", "hits", "success_rate")


class ReportInputError(Exception):
    """A result file the report cannot use; the message starts with the file's path."""

    def __init__(self, path, message):
        super().__init__("%s: %s" % (path, message))
        self.path = path


def _number(path, line, column, text):
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise ReportInputError(path, "line %d: column '%s': '%s' is not a number" % (line, column, text))


def read_runs(path):
    """runs.csv -> (header, varied column names, list of run dicts). Empty fields -> NaN."""
    if not os.path.isfile(path):
        raise ReportInputError(path, "missing (is this a folder written by `interceptsim batch`?)")
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ReportInputError(path, "cannot be read (%s)" % e)
    if not rows:
        raise ReportInputError(path, "empty (no header row)")
    header = rows[0]
    missing = [c for c in REQUIRED_RUN_COLUMNS if c not in header]
    if missing:
        raise ReportInputError(path, "header lacks column(s) %s" % ", ".join(missing))
    varied = [c for c in header if c not in FIXED_RUN_COLUMNS]
    runs, seen = [], set()
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise ReportInputError(path, "line %d has %d fields, the header %d" % (line, len(row), len(header)))
        rec = {}
        for name, text in zip(header, row):
            rec[name] = text if name in TEXT_RUN_COLUMNS else _number(path, line, name, text)
        if rec["hit"] not in (0.0, 1.0):
            raise ReportInputError(path, "line %d: column 'hit' must be 0 or 1" % line)
        for key in ("run", "cell"):
            if not (math.isfinite(rec[key]) and rec[key] == int(rec[key]) and rec[key] >= 0):
                raise ReportInputError(path, "line %d: column '%s' must be a run/cell index" % (line, key))
            rec[key] = int(rec[key])
        if rec["run"] in seen:
            raise ReportInputError(path, "line %d: run %d appears twice" % (line, rec["run"]))
        seen.add(rec["run"])
        rec["hit"] = rec["hit"] == 1.0
        for c in FIXED_RUN_COLUMNS:
            rec.setdefault(c, "" if c in TEXT_RUN_COLUMNS else math.nan)
        rec["vary"] = {c: rec[c] for c in varied}
        runs.append(rec)
    return header, varied, runs


def read_summary(path):
    """summary.json as a dict; checks the keys the report relies on."""
    if not os.path.isfile(path):
        raise ReportInputError(path, "missing (is this a folder written by `interceptsim batch`?)")
    try:
        doc = results.read_json(path)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise ReportInputError(path, "not valid JSON (%s)" % e)
    if not isinstance(doc, dict):
        raise ReportInputError(path, "expected a JSON object")
    for key in ("runs", "hits"):
        if not isinstance(doc.get(key), int):
            raise ReportInputError(path, "key '%s': expected a whole number" % key)
    # Written since run errors are left out of the success rate; older files lack them.
    for key in ("valid_runs", "run_errors"):
        if key in doc and not isinstance(doc[key], int):
            raise ReportInputError(path, "key '%s': expected a whole number" % key)
    for key in ("success_rate", "cep_m"):
        if doc.get(key) is not None and not isinstance(doc[key], (int, float)):
            raise ReportInputError(path, "key '%s': expected a number or null" % key)
    ci = doc.get("success_rate_ci95")
    if ci is not None and not (isinstance(ci, list) and len(ci) == 2 and all(isinstance(x, (int, float)) for x in ci)):
        raise ReportInputError(path, "key 'success_rate_ci95': expected [lo, hi] or null")
    listed = doc.get("run_error_list", [])
    if not isinstance(listed, list) or not all(
            isinstance(e, dict) and isinstance(e.get("run"), int) and isinstance(e.get("termination"), str)
            and isinstance(e.get("message"), str) for e in listed):
        raise ReportInputError(path, "key 'run_error_list': expected a list of objects with an integer 'run' "
                                     "and strings 'termination', 'message'")
    if not isinstance(doc.get("hit_radius_m"), (int, float)) or not doc["hit_radius_m"] > 0:
        raise ReportInputError(path, "key 'hit_radius_m': expected a positive number")
    cells = doc.get("cells", [])
    if not isinstance(cells, list) or not all(isinstance(c, dict) and isinstance(c.get("cell"), int)
                                              for c in cells):
        raise ReportInputError(path, "key 'cells': expected a list of objects with an integer 'cell'")
    for c in cells:
        if "valid_runs" in c and not isinstance(c["valid_runs"], int):
            raise ReportInputError(path, "cell %d: key 'valid_runs': expected a whole number" % c["cell"])
    return doc


def grid_of(summary, varied):
    """The grid sweep: ([dimension path, ...] in runs.csv column order, {cell: (value, ...)})."""
    cells = summary.get("cells", [])
    if not cells:
        return [], {}
    keys = set()
    for c in cells:
        keys.update(k for k, v in c.items() if k not in CELL_KEYS and isinstance(v, (int, float)))
    dims = [c for c in varied if c in keys] + sorted(keys - set(varied))
    return dims, {c["cell"]: tuple(float(c.get(d, math.nan)) for d in dims) for c in cells}


def trace_path(folder, run):
    return os.path.join(folder, "traces", "run_%05d.csv" % run)


def read_trace(folder, run):
    """DIR/traces/run_NNNNN.csv as {column: array}, or None when the run has no trace."""
    path = trace_path(folder, run)
    if not os.path.isfile(path):
        return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # a header-only trace: "no data"
            t = results.read_table(path)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise ReportInputError(path, "malformed trace (%s)" % str(e).replace(path + ": ", ""))
    missing = [c for c in TRACE_COLUMNS if c not in t]
    if missing:
        raise ReportInputError(path, "trace lacks column(s) %s" % ", ".join(missing))
    if t["t_s"].size and not np.all(np.isfinite(t["t_s"])):
        raise ReportInputError(path, "column 't_s' has non-finite values")
    return t


def _relative_asset(index_path, folder, entry_no, key, rel):
    if not isinstance(rel, str) or not rel:
        raise ReportInputError(index_path, "videos[%d].%s: expected a path relative to the campaign folder" % (entry_no, key))
    norm = os.path.normpath(rel)
    if os.path.isabs(rel) or norm.startswith(".."):
        raise ReportInputError(index_path, "videos[%d].%s: '%s' is not inside the campaign folder" % (entry_no, key, rel))
    full = os.path.join(folder, norm)
    return {"src": norm.replace(os.sep, "/"), "exists": os.path.isfile(full) and os.path.getsize(full) > 0}


def read_videos(folder):
    """DIR/videos/index.json -> list of video entries, or None when there is no index."""
    path = os.path.join(folder, "videos", "index.json")
    if not os.path.isfile(path):
        return None
    try:
        doc = results.read_json(path)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise ReportInputError(path, "not valid JSON (%s)" % e)
    if not isinstance(doc, dict) or not isinstance(doc.get("videos"), list):
        raise ReportInputError(path, "expected {\"videos\": [...]}")
    out = []
    for i, v in enumerate(doc["videos"]):
        if not isinstance(v, dict) or not isinstance(v.get("run"), int):
            raise ReportInputError(path, "videos[%d]: expected an object with an integer 'run'" % i)
        views = [(k, _relative_asset(path, folder, i, k, v[k])) for k in ("onboard", "chase") if k in v]
        if not views:
            raise ReportInputError(path, "videos[%d]: names neither 'onboard' nor 'chase'" % i)
        sizes = {"onboard": (v.get("width"), v.get("height")),
                 "chase": (v.get("chase_width", v.get("width")), v.get("chase_height", v.get("height")))}
        for name, view in views:
            view["width"], view["height"] = sizes[name]
        out.append({"label": str(v.get("label", "")), "run": v["run"], "views": views,
                    "fps": v.get("fps"), "frames": v.get("frames")})
    return out


METHOD_KINDS = ("verify", "particle", "certify")


def method_sources(folder, extra):
    """[(kind, folder)] of verify/particle/certify outputs: DIR/verify, DIR/particle,
    DIR/certify and each --method DIR (itself holding verify.json, particle.json or
    certify.json, or verify/, particle/ and certify/ below it)."""
    found = []

    def probe(d, explicit):
        hit = False
        for kind in METHOD_KINDS:
            if os.path.isfile(os.path.join(d, kind + ".json")):
                found.append((kind, d))
                hit = True
        for kind in METHOD_KINDS:
            sub = os.path.join(d, kind)
            if os.path.isfile(os.path.join(sub, kind + ".json")):
                found.append((kind, sub))
                hit = True
        if explicit and not hit:
            raise ReportInputError(d, "--method: holds none of verify.json, particle.json, certify.json "
                                      "(nor verify/, particle/ or certify/ folders with them)")

    for kind in METHOD_KINDS:
        sub = os.path.join(folder, kind)
        if os.path.isfile(os.path.join(sub, kind + ".json")):
            found.append((kind, sub))
    for d in extra or []:
        if not os.path.isdir(d):
            raise ReportInputError(d, "--method: no such folder")
        probe(d, True)
    unique = []
    for kind, d in found:
        if (kind, os.path.realpath(d)) not in [(k, os.path.realpath(x)) for k, x in unique]:
            unique.append((kind, d))
    return unique


def read_text(path):
    """A text file's content, or None when it is absent."""
    if not os.path.isfile(path):
        return None
    try:
        with open(path, "r", encoding="utf-8") as f:
            return f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise ReportInputError(path, "cannot be read (%s)" % e)


def select_runs(runs, requests, runs_csv):
    """Runs for the per-run figures: best, median and worst by miss distance, then every
    request ('best' | 'median' | 'worst' | run index). Sort key (miss_distance_m, run);
    median = element (n - 1) // 2. Returns [(label, run dict)] without repeats."""
    ranked = sorted((r for r in runs if math.isfinite(r["miss_distance_m"])),
                    key=lambda r: (r["miss_distance_m"], r["run"]))
    by_label = {}
    if ranked:
        by_label = {"best": ranked[0], "median": ranked[(len(ranked) - 1) // 2], "worst": ranked[-1]}
    by_index = {r["run"]: r for r in runs}
    chosen = []

    def add(label, rec):
        for i, (lab, r) in enumerate(chosen):
            if r["run"] == rec["run"]:
                if label not in lab.split(" / "):
                    chosen[i] = (lab + " / " + label, r)
                return
        chosen.append((label, rec))

    for label in ("best", "median", "worst"):
        if label in by_label:
            add(label, by_label[label])
    for req in requests or []:
        if req in ("best", "median", "worst"):
            if req not in by_label:
                raise ReportInputError(runs_csv, "--run %s: no run has a miss distance" % req)
            add(req, by_label[req])
            continue
        try:
            idx = int(req)
        except ValueError:
            raise ReportInputError(runs_csv, "--run '%s': expected best, median, worst or a run index" % req)
        if idx not in by_index:
            raise ReportInputError(runs_csv, "--run %d: no such run" % idx)
        add("run %d" % idx, by_index[idx])
    return chosen
