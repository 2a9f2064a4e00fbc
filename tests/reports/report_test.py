"""Tests of the campaign report (isim_reports.campaign_report) on synthetic campaign folders,
run by pytest with the build venv's python (isim_reports installed there); one ctest per test.

  ISIM_TEST_WORK=WORK [ISIM_CLI=INTERCEPTSIM] python -m pytest report_test.py[::test_CASE]

WORK: the folder the cases write into (default: a temporary one). The full report (fixture
`full`, WORK/full) is made once per pytest run, or, with ISIM_REPORTS_FULL_BUILT=1, taken as made
by an earlier run of test_build (ctest: the fixture test reports.SyntheticCampaignReport).

  build     make WORK/full (2-D sweep, traces, videos, verify/particle) and its report (fixture)
  numbers   the summary numbers printed in WORK/full/report.html equal those computed here from
            runs.csv with numpy (acceptance 4): runs, valid runs, run errors, and the success rate,
            its interval and the statistics over the valid runs only
  errors    WORK/full/report.html has a Run errors section listing every run error of runs.csv
            (run, termination, message; escaped), the cells table counts valid runs, and the
            fixture tells the definitions apart (run errors change the rate and the statistics)
  links     every <img>/<video>/<source> of WORK/full/report.html is a relative link to an existing
            non-empty file, and the figures listed in the issue are there (acceptance 1)
  chromium  headless Chromium loads WORK/full/report.html: no broken image, as many images as
            figures, every video with a duration > 0 (acceptance 2; skipped without chromium)
  mismatch  a summary.json that disagrees with runs.csv: the report prints runs.csv's numbers and
            lists each difference
  grids     1-D sweep (bars), 3-D sweep (panels), no sweep (no cell figure); the cells table
  allerrors every run errored: the report renders, success rate and interval n/a, every run listed
  legacy    a summary.json of before run errors (no valid_runs): accepted, its numbers checked with
            its own definition (every row), the report's over the valid runs
  badinput  missing folder/runs.csv/summary.json, malformed files, unknown --run: exit 2 naming
            the file, nothing written, a previous report left as it was
  cli       `interceptsim report` ($ISIM_CLI): prints the report's path; exit 2 (file named) for
            bad input
make_campaign.py (beside this file) imports because pytest, or Python running e2e_check.py,
puts this folder on sys.path.
"""

import csv
import hashlib
import html
import html.parser
import json
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

import make_campaign

PYTHON = sys.executable  # the venv's: its isim_reports is the one tested


class Failure(AssertionError):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def run_report(folder, *extra):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([PYTHON, "-m", "isim_reports.campaign_report", folder] + list(extra),
                          capture_output=True, text=True, env=env, timeout=120)


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


class Page(html.parser.HTMLParser):
    """Collects asset links, summary rows (tr[data-key] -> td text), warnings and <pre> text."""

    def __init__(self):
        super().__init__()
        self.links, self.rows, self.warnings, self.pre = [], {}, [], ""
        self._key = self._in_td = self._in_li = self._in_pre = None
        self._text = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag in ("img", "video", "source") and "src" in a:
            self.links.append((tag, a["src"]))
        if tag == "tr" and "data-key" in a:
            self._key = a["data-key"]
        if tag == "td" and self._key:
            self._in_td, self._text = True, []
        if tag == "li":
            self._in_li, self._text = True, []
        if tag == "pre":
            self._in_pre = True

    def handle_endtag(self, tag):
        if tag == "td" and self._in_td:
            self.rows[self._key] = "".join(self._text).strip()
            self._in_td, self._key = None, None
        if tag == "li" and self._in_li:
            self.warnings.append("".join(self._text).strip())
            self._in_li = None
        if tag == "pre":
            self._in_pre = None

    def handle_data(self, data):
        if self._in_td or self._in_li:
            self._text.append(data)
        if self._in_pre:
            self.pre += data


def parse(path):
    p = Page()
    with open(path, encoding="utf-8") as f:
        p.feed(f.read())
    return p


def numbers_in(text):
    return [float(x) for x in re.findall(r"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text)]


RUN_ERRORS = ("run_error", "integrator_failure", "non_finite_state")  # not evaluated: not misses


def read_rows(folder):
    with open(os.path.join(folder, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def truth(folder):
    """The summary computed here from runs.csv (numpy, linear percentiles = campaign_summary.cpp
    Quantile). Outcomes over the valid runs (rows that are not run errors); None without any."""
    rows = read_rows(folder)
    valid = [r for r in rows if r["termination"] not in RUN_ERRORS]
    fl = lambda r, k: float(r[k]) if r[k] != "" else math.nan  # noqa: E731
    n = len(valid)
    k = sum(r["hit"] == "1" for r in valid)
    z = 1.959963984540054
    out = {"runs": len(rows), "valid_runs": n, "run_errors": len(rows) - n, "hits": k,
           "success_rate": None, "ci": None}
    if n:
        p = k / n
        centre, half = (p + z * z / (2 * n)) / (1 + z * z / n), z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
        out.update(success_rate=p, ci=(max(0, centre - half), min(1, centre + half)))
    for key in ("miss_distance_m", "time_to_closest_s", "speed_at_closest_mps"):
        v = np.array([fl(r, key) for r in valid])
        v = v[np.isfinite(v)]
        out[key] = ({"mean": v.mean(), "median": np.percentile(v, 50), "p95": np.percentile(v, 95), "max": v.max()}
                    if v.size else dict.fromkeys(("mean", "median", "p95", "max")))
    h = np.array([fl(r, "impact_h_m") for r in valid])
    vv = np.array([fl(r, "impact_v_m") for r in valid])
    ok = np.isfinite(h) & np.isfinite(vv)
    out["cep_m"] = float(np.median(np.hypot(h[ok], vv[ok]))) if ok.any() else None
    out["terminations"] = {}
    for r in rows:
        out["terminations"][r["termination"]] = out["terminations"].get(r["termination"], 0) + 1
    out["errors"] = [(int(r["run"]), r["termination"], r["message"]) for r in rows if r["termination"] in RUN_ERRORS]
    return out


def printed(page, key):
    check(key in page.rows, "report.html has no summary row '%s'" % key)
    return page.rows[key]


def near4(text, want, what):
    """The first number in `text` equals `want` to the 4 significant digits printed (n/a for None)."""
    if want is None:
        check(text == "n/a", "%s: report prints '%s', runs.csv has no value (n/a)" % (what, text))
        return
    got = numbers_in(text)
    check(got, "%s: no number in '%s'" % (what, text))
    check(abs(got[0] - want) <= 5.001e-4 * abs(want) + 1e-12,
          "%s: report prints %s, runs.csv gives %.6g" % (what, text, want))


def check_numbers(folder):
    page = parse(os.path.join(folder, "report.html"))
    t = truth(folder)
    for key in ("runs", "valid_runs", "run_errors", "hits"):
        check(numbers_in(printed(page, key)) == [t[key]], "%s: %s != %d" % (key, page.rows.get(key), t[key]))
    if t["success_rate"] is None:
        check(printed(page, "success_rate").startswith("n/a") and printed(page, "success_rate_ci95") == "n/a",
              "no valid run: success rate '%s', interval '%s', expected n/a"
              % (page.rows["success_rate"], page.rows["success_rate_ci95"]))
    else:
        sr = numbers_in(printed(page, "success_rate"))
        check(abs(sr[0] - t["success_rate"]) <= 5.001e-5 and sr[1:] == [t["hits"], t["valid_runs"]],
              "success rate: '%s' vs %.6f (%d/%d valid runs)"
              % (page.rows["success_rate"], t["success_rate"], t["hits"], t["valid_runs"]))
        ci = numbers_in(printed(page, "success_rate_ci95"))
        check(len(ci) == 2 and all(abs(a - b) <= 5.001e-5 for a, b in zip(ci, t["ci"])),
              "Wilson interval: '%s' vs %.5f - %.5f" % (page.rows["success_rate_ci95"], *t["ci"]))
    near4(printed(page, "cep_m"), t["cep_m"], "CEP")
    for group in ("miss_distance_m", "time_to_closest_s", "speed_at_closest_mps"):
        for stat in ("mean", "median", "p95", "max"):
            key = "%s.%s" % (group, stat)
            near4(printed(page, key), t[group][stat], key)
    terms = printed(page, "terminations")
    for reason, count in t["terminations"].items():
        check(re.search(r"\b%s %d\b" % (re.escape(reason), count), terms),
              "terminations: '%s' lacks '%s %d'" % (terms, reason, count))
    listed = run_error_rows(folder)
    if not t["errors"]:
        check(listed is None, "a Run errors section without run errors in runs.csv")
    else:
        check(listed == t["errors"][:1000], "Run errors table %s, runs.csv has %s" % (listed, t["errors"]))
    return page


def run_error_rows(folder):
    """[(run, termination, message)] of report.html's Run errors table (None without one)."""
    raw = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
    table = re.search(r'<table id="run-errors-table">(.*?)</table>', raw, re.S)
    if not table:
        check('id="run-errors"' not in raw, "a Run errors heading without its table")
        return None
    rows = re.findall(r'<tr data-run="(\d+)"><td>(\d+)</td><td>(.*?)</td><td>(.*?)</td></tr>', table.group(1))
    check(all(a == b for a, b, _, _ in rows), "run-errors-table: data-run differs from the run shown")
    check(len(rows) == len(re.findall(r"<tr", table.group(1))) - 1, "run-errors-table: unparsed rows")
    return [(int(run), html.unescape(term), html.unescape(msg)) for run, _, term, msg in rows]


def cells_rows(folder):
    """{cell: {column header: text}} of report.html's sweep-cells table."""
    raw = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
    table = re.search(r'<table id="cells-table">(.*?)</table>', raw, re.S)
    check(table, "no cells table")
    head = [html.unescape(x) for x in re.findall(r"<th>(.*?)</th>", table.group(1))]
    out = {}
    for tr in re.findall(r"<tr><td>(.*?)</td></tr>", table.group(1)):
        cols = [html.unescape(x) for x in tr.split("</td><td>")]
        check(len(cols) == len(head), "cells table: %d columns, header %d" % (len(cols), len(head)))
        out[int(cols[0])] = dict(zip(head, cols))
    return out


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    """WORK: $ISIM_TEST_WORK (ctest), else a temporary folder."""
    path = os.environ.get("ISIM_TEST_WORK")
    if not path:
        return str(tmp_path_factory.mktemp("reports"))
    path = os.path.abspath(path)
    os.makedirs(path, exist_ok=True)
    return path


@pytest.fixture(scope="session")
def full(work):
    """WORK/full with its report: made here once, or as made by test_build's earlier run."""
    folder = os.path.join(work, "full")
    if os.environ.get("ISIM_REPORTS_FULL_BUILT") == "1":
        check(os.path.isfile(os.path.join(folder, "report.html")), "no %s/report.html: run test_build first" % folder)
    else:
        build_full(folder)
    return folder


def test_build(full):
    check(os.environ.get("ISIM_REPORTS_FULL_BUILT") != "1", "ISIM_REPORTS_FULL_BUILT=1: nothing was built")


def build_full(folder):
    fresh(folder)
    rows = make_campaign.build(folder, grid_dims=2)
    make_campaign.add_videos(folder, rows, labels=("best", "worst"))
    make_campaign.add_method(folder)
    r = run_report(folder)
    check(r.returncode == 0, "report failed (%d): %s" % (r.returncode, r.stderr))
    check(r.stdout.strip() == os.path.join(folder, "report.html"), "printed '%s'" % r.stdout.strip())
    check("warning" not in r.stderr, "unexpected warnings: " + r.stderr)


def test_numbers(full):
    folder = full
    page = check_numbers(folder)
    check(not page.warnings, "a consistent summary.json was flagged: %s" % page.warnings)
    # The miss-distance statistics are not trivially equal: a wrong quantile would differ.
    t = truth(folder)
    v = [float(r["miss_distance_m"]) for r in csv.DictReader(open(os.path.join(folder, "runs.csv"))) if r["miss_distance_m"]]
    check(abs(t["miss_distance_m"]["p95"] - np.percentile(v, 95, method="nearest")) > 1e-6,
          "fixture too regular to tell quantile definitions apart")
    check(printed(page, "seed") == "11" and printed(page, "scenario") == "synthetic_sweep",
          "seed/scenario rows: %s / %s" % (page.rows.get("seed"), page.rows.get("scenario")))


EXPECTED_FIGURES = ["miss_histogram.png", "miss_cdf.png", "impact_points.png", "success_by_cell.png",
                    "pbar_bundle.png", "time_to_closest.png", "terminations.png",
                    "verify/verify_maps.png", "verify/verify_all_maps.png", "particle/particle_trajectories.png",
                    "certify/certify_maps.png"]


def selected_runs(folder):
    rows = [r for r in csv.DictReader(open(os.path.join(folder, "runs.csv"))) if r["miss_distance_m"]]
    rows.sort(key=lambda r: (float(r["miss_distance_m"]), int(r["run"])))
    return [int(rows[0]["run"]), int(rows[(len(rows) - 1) // 2]["run"]), int(rows[-1]["run"])]


def expected_figures(folder):
    per_run = ["run_%05d_%s.png" % (i, kind) for i in selected_runs(folder) for kind in ("velocity", "image", "trajectory")]
    return ["report/" + f for f in EXPECTED_FIGURES + per_run]


def test_links(full):
    folder = full
    page = parse(os.path.join(folder, "report.html"))
    check(page.links, "no links in report.html")
    for tag, src in page.links:
        check(not re.match(r"^[a-z]+:", src) and not src.startswith("/") and ".." not in src.split("/"),
              "<%s src=%s> is not a relative link inside the folder" % (tag, src))
        path = os.path.join(folder, src)
        check(os.path.isfile(path) and os.path.getsize(path) > 0, "<%s src=%s> does not resolve to a non-empty file" % (tag, src))
    imgs = sorted(src for tag, src in page.links if tag == "img")
    want = sorted(expected_figures(folder))
    check(imgs == want, "figures differ from the expected list:\n  missing %s\n  extra %s"
          % (sorted(set(want) - set(imgs)), sorted(set(imgs) - set(want))))
    pngs = sorted(os.path.relpath(os.path.join(r, f), folder) for r, _, fs in os.walk(os.path.join(folder, "report")) for f in fs)
    check(pngs == want, "report/ holds other files than the page shows: %s" % sorted(set(pngs) ^ set(want)))
    videos = [src for tag, src in page.links if tag in ("video", "source")]
    check(len(videos) == 4, "expected 4 videos (best, worst x onboard, chase), got %s" % videos)
    leftovers = [f for f in os.listdir(folder) if f.startswith(".report")]
    check(not leftovers, "temporary files left behind: %s" % leftovers)
    # The resolved scenario is shown verbatim and escaped.
    raw = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
    check("synthetic <b>fixture</b>" in page.pre and "<b>fixture</b>" not in raw,
          "scenario.resolved.yaml is not shown HTML-escaped in a <pre>")
    check("http://" not in raw and "https://" not in raw, "report.html references the network")


def chromium_binary():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def test_chromium(work, full):
    exe = chromium_binary()
    if not exe:
        pytest.skip("chromium not installed")
    folder = full
    profile = fresh(os.path.join(work, "chromium_profile"))
    r = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--user-data-dir=" + profile,
                        "--virtual-time-budget=8000", "--dump-dom", "file://" + os.path.join(folder, "report.html")],
                       capture_output=True, text=True, timeout=90)
    m = re.search(r"<body([^>]*)>", r.stdout)
    check(m, "no <body> in chromium's DOM dump (exit %d): %s" % (r.returncode, r.stderr[-2000:]))
    attrs = dict(re.findall(r'([\w-]+)="([^"]*)"', m.group(1)))
    print("body attributes:", attrs)
    n_fig = len(expected_figures(folder))
    check(attrs.get("data-images-total") == str(n_fig), "images_total %s, expected %d figures" % (attrs.get("data-images-total"), n_fig))
    check(attrs.get("data-images-broken") == "0", "broken images: %s" % attrs.get("data-images-broken"))
    check(attrs.get("data-images-pending") == "0", "images still loading: %s" % attrs.get("data-images-pending"))
    durations = attrs.get("data-video-durations", "").split(",")
    check(attrs.get("data-videos-total") == "4" and len(durations) == 4, "videos: %s" % attrs)
    for d in durations:
        check(re.match(r"^\d+(\.\d+)?$", d) and float(d) > 0, "a video has no duration: %s" % durations)
    # The clips are 2 s and 3 s long (make_campaign.add_videos).
    check(sorted(round(float(d)) for d in durations) == [2, 2, 3, 3], "durations %s" % durations)


def test_mismatch(work):
    folder = fresh(os.path.join(work, "mismatch"))

    def corrupt(s):
        s["success_rate"] = 0.99
        s["miss_distance_m"]["median"] = 0.001
        s["cells"][0]["hits"] += 1
        s["valid_runs"] += 1
        s["cells"][1]["valid_runs"] -= 1
        s["run_error_list"][1]["message"] = "another message"
    make_campaign.build(folder, grid_dims=2, traces=False, corrupt=corrupt)
    r = run_report(folder)
    check(r.returncode == 0, "report failed: " + r.stderr)
    page = check_numbers(folder)
    joined = " | ".join(page.warnings)
    for what in ("success_rate:", "miss_distance_m.median", "cell 0:", "valid_runs:", "cell 1: runs.csv has 2 valid runs",
                 "run_error_list[1]"):
        check(what in joined, "the difference in %s is not reported: %s" % (what, joined))
    check(len(page.warnings) == 6, "expected 6 differences, got %s" % page.warnings)
    check("warning" in r.stderr, "no warning on stderr")
    imgs = [s for t, s in page.links if t == "img"]
    check(not any("run_" in s or "pbar_bundle" in s for s in imgs), "trace figures without traces: %s" % imgs)


def test_grids(work):
    for dims, want_cells in ((1, 2), (3, 12), (0, 0)):
        folder = fresh(os.path.join(work, "grid%d" % dims))
        make_campaign.build(folder, grid_dims=dims, runs_per_cell=3, traces=False)
        r = run_report(folder)
        check(r.returncode == 0, "%d-D sweep: report failed: %s" % (dims, r.stderr))
        raw = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
        has = os.path.isfile(os.path.join(folder, "report", "success_by_cell.png"))
        check(has == (dims > 0), "%d-D sweep: success_by_cell.png %s" % (dims, "missing" if dims else "drawn"))
        table = re.search(r'<table id="cells-table">(.*?)</table>', raw, re.S)
        rows = len(re.findall(r"<tr>", table.group(1))) - 1 if table else 0
        check(rows == want_cells, "%d-D sweep: cells table has %d rows, expected %d" % (dims, rows, want_cells))
        check_numbers(folder)


def test_errors(full):
    folder = full
    t = truth(folder)
    rows = read_rows(folder)
    # The fixture tells the definitions apart: each kind of run error, a policy_error counted as
    # a valid miss, a rate over valid runs unlike hits/runs, and a run error with a miss distance.
    check(sorted({term for _, term, _ in t["errors"]}) == sorted(RUN_ERRORS), "fixture run errors: %s" % t["errors"])
    check(t["valid_runs"] == t["runs"] - 3 and t["terminations"].get("policy_error") == 1,
          "fixture: %d valid of %d runs, terminations %s" % (t["valid_runs"], t["runs"], t["terminations"]))
    check(abs(t["hits"] / t["runs"] - t["success_rate"]) > 1e-3, "fixture: run errors do not change the rate")
    every = np.array([float(r["miss_distance_m"]) for r in rows if r["miss_distance_m"]])
    check(abs(every.mean() - t["miss_distance_m"]["mean"]) > 1e-6, "fixture: no run error with a miss distance")
    page = check_numbers(folder)
    check(not page.warnings, "a consistent summary.json was flagged: %s" % page.warnings)
    raw = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
    m = re.search(r'<p id="run-errors-count" data-run-errors="(\d+)">(.*?)</p>', raw, re.S)
    check(m and int(m.group(1)) == 3, "run errors count: %s" % (m.group(0) if m else "missing"))
    text = " ".join(m.group(2).split())
    check(text.startswith("3 of %d runs" % t["runs"]), "run errors sentence: %s" % text)
    for term in RUN_ERRORS:
        check("%s 1" % term in text, "run errors sentence lacks '%s 1': %s" % (term, text))
    check(make_campaign.DEFAULT_RUN_ERRORS[3][1] in [msg for _, _, msg in run_error_rows(folder)],
          "the quoted run_error message is not shown whole")
    check("<invalid>" not in raw and "&lt;invalid&gt;" in raw, "a run error message is not HTML-escaped")
    # Sweep cells: valid runs and hits / valid runs, from runs.csv.
    cells = cells_rows(folder)
    check(sorted(cells) == sorted({int(r["cell"]) for r in rows}), "cells table: cells %s" % sorted(cells))
    columns = (["cell"] + list(make_campaign.GRIDS)[:2]
               + ["runs", "valid runs", "hits", "success rate (hits / valid runs)", "95 % Wilson"])
    check(all(list(c) == columns for c in cells.values()), "cells table columns %s, expected %s"
          % (list(cells[0]), columns))
    for c, got in cells.items():
        cr = [r for r in rows if int(r["cell"]) == c]
        cv = [r for r in cr if r["termination"] not in RUN_ERRORS]
        k = sum(r["hit"] == "1" for r in cv)
        want = {"runs": str(len(cr)), "valid runs": str(len(cv)), "hits": str(k),
                "success rate (hits / valid runs)": "%.3f" % (k / len(cv))}
        check(all(got.get(h) == v for h, v in want.items()), "cell %d: %s, expected %s" % (c, got, want))
    check(any(cells[c]["runs"] != cells[c]["valid runs"] for c in cells), "fixture: no cell with a run error")


def test_allerrors(work):
    for dims in (1, 0):
        folder = fresh(os.path.join(work, "allerrors%d" % dims))
        rows = make_campaign.build(folder, grid_dims=dims, runs_per_cell=3, traces=False, run_errors="all")
        summary = json.load(open(os.path.join(folder, "summary.json")))
        check(summary["valid_runs"] == 0 and summary["success_rate"] is None, "fixture: %s" % summary)
        r = run_report(folder)
        check(r.returncode == 0 and "Traceback" not in r.stderr, "every run errored: report failed (%d): %s"
              % (r.returncode, r.stderr))
        page = check_numbers(folder)
        check(not page.warnings, "a consistent summary.json was flagged: %s" % page.warnings)
        t = truth(folder)
        check(t["valid_runs"] == 0 and t["run_errors"] == len(rows), "every run should have errored: %s" % t)
        check(len(run_error_rows(folder)) == len(rows), "not every run is listed as a run error")
        # Integrator failures keep their miss distances in runs.csv; no figure draws them.
        check(any(row["miss_distance_m"] for row in read_rows(folder)), "fixture: no run error with a miss distance")
        for name in ("miss_histogram.png", "miss_cdf.png", "impact_points.png", "time_to_closest.png"):
            check(not os.path.exists(os.path.join(folder, "report", name)), "%s drawn without a valid run" % name)
        check(os.path.isfile(os.path.join(folder, "report", "terminations.png")), "no terminations figure")
        if dims:
            cells = cells_rows(folder)
            check(len(cells) == 2 and all(c["valid runs"] == "0" and c["success rate (hits / valid runs)"] == "n/a"
                                          and c["95 % Wilson"] == "n/a" for c in cells.values()),
                  "cells table without valid runs: %s" % cells)


def test_legacy(work):
    folder = fresh(os.path.join(work, "legacy"))
    make_campaign.build(folder, grid_dims=2, traces=False, legacy=True)
    summary = json.load(open(os.path.join(folder, "summary.json")))
    check("valid_runs" not in summary and "run_error_list" not in summary, "fixture is not an older summary.json")
    r = run_report(folder)
    check(r.returncode == 0, "older summary.json: report failed: " + r.stderr)
    page = check_numbers(folder)
    # Checked with its own definition (every row): no difference, although the rates differ.
    check(not page.warnings, "an older, consistent summary.json was flagged: %s" % page.warnings)
    t = truth(folder)
    check(abs(summary["success_rate"] - t["success_rate"]) > 1e-3, "fixture: the definitions agree")
    raw = open(os.path.join(folder, "report.html"), encoding="utf-8").read()
    check("predates the run-error definition" in raw, "no note that summary.json counts run errors as misses")
    # ... and still checked.
    folder = fresh(os.path.join(work, "legacy_mismatch"))

    def corrupt(s):
        s["miss_distance_m"]["mean"] += 0.01
    make_campaign.build(folder, grid_dims=2, traces=False, legacy=True, corrupt=corrupt)
    r = run_report(folder)
    check(r.returncode == 0, "older summary.json: report failed: " + r.stderr)
    page = check_numbers(folder)
    check(len(page.warnings) == 1 and "miss_distance_m.mean" in page.warnings[0],
          "expected the one difference in miss_distance_m.mean, got %s" % page.warnings)


def expect_exit2(folder, needle, *extra, before=None):
    r = run_report(folder, *extra)
    check(r.returncode == 2, "%s: exit %d, expected 2 (stderr: %s)" % (needle, r.returncode, r.stderr))
    check(needle in r.stderr and "Traceback" not in r.stderr, "stderr does not name %s: %s" % (needle, r.stderr))
    if os.path.isdir(folder):
        leftovers = [f for f in os.listdir(folder) if f.startswith(".report")]
        check(not leftovers, "temporary files left behind: %s" % leftovers)
        if before is None:
            check(not os.path.exists(os.path.join(folder, "report.html")) and
                  not os.path.exists(os.path.join(folder, "report")), "%s: a report was written" % needle)
        else:
            check(snapshot(folder) == before, "%s: the previous report was changed" % needle)


def snapshot(folder):
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            if root.startswith(os.path.join(folder, "report")) or f == "report.html":
                p = os.path.join(root, f)
                out[os.path.relpath(p, folder)] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out


def test_badinput(work):
    base = fresh(os.path.join(work, "bad"))
    expect_exit2(os.path.join(base, "no_such_dir"), "no_such_dir")
    proto = os.path.join(base, "proto")
    make_campaign.build(proto, grid_dims=1, runs_per_cell=3)

    def variant(name, mutate):
        d = os.path.join(base, name)
        shutil.copytree(proto, d)
        mutate(d)
        return d

    expect_exit2(variant("no_runs", lambda d: os.remove(os.path.join(d, "runs.csv"))), "runs.csv")
    expect_exit2(variant("no_summary", lambda d: os.remove(os.path.join(d, "summary.json"))), "summary.json")

    def bad_number(d):
        p = os.path.join(d, "runs.csv")
        lines = open(p).read().splitlines()
        f = next(csv.reader([lines[3]]))
        f[5] = "abc"
        lines[3] = ",".join('"%s"' % x if "," in x else x for x in f)
        open(p, "w").write("\n".join(lines) + "\n")
    expect_exit2(variant("bad_number", bad_number), "runs.csv: line 4: column 'miss_distance_m'")
    expect_exit2(variant("bad_header", lambda d: open(os.path.join(d, "runs.csv"), "w").write("run,cell\n0,0\n")),
                 "runs.csv: header lacks column(s) termination")
    expect_exit2(variant("bad_json", lambda d: open(os.path.join(d, "summary.json"), "w").write("{\"runs\": 3,")),
                 "summary.json: not valid JSON")

    def bad_error_list(d):
        p = os.path.join(d, "summary.json")
        doc = json.load(open(p))
        doc["run_error_list"] = [{"run": "3", "termination": "run_error", "message": ""}]
        json.dump(doc, open(p, "w"))
    expect_exit2(variant("bad_error_list", bad_error_list), "summary.json: key 'run_error_list'")
    expect_exit2(variant("bad_index", lambda d: (os.makedirs(os.path.join(d, "videos")),
                                                 open(os.path.join(d, "videos", "index.json"), "w").write('{"videos": [{"run": 1, "onboard": "../x.mp4"}]}'))),
                 "index.json: videos[0].onboard")
    expect_exit2(variant("unknown_run", lambda d: None), "--run 999: no such run", "--run", "999")
    # A malformed trace, after a good report: exit 2 and the previous report left whole.
    d = variant("keeps_previous", lambda d: None)
    r = run_report(d)
    check(r.returncode == 0, "report failed: " + r.stderr)
    before = snapshot(d)
    check(len(before) > 5, "no previous report to keep")
    trace = os.path.join(d, "traces", "run_00000.csv")
    open(trace, "a").write("1.0,oops\n")
    expect_exit2(d, "run_00000.csv", before=before)


def test_cli(work):
    cli = os.environ.get("ISIM_CLI")
    if not cli or not os.access(cli, os.X_OK):
        raise Failure("no executable interceptsim at %s (build the interceptsim target)" % cli)
    folder = fresh(os.path.join(work, "cli"))
    make_campaign.build(folder, grid_dims=1, runs_per_cell=3)
    r = subprocess.run([cli, "report", folder, "--run", "4", "median"], capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "interceptsim report: exit %d: %s" % (r.returncode, r.stderr))
    html_path = os.path.join(folder, "report.html")
    check(r.stdout.strip() == html_path, "printed '%s', expected %s" % (r.stdout.strip(), html_path))
    check(os.path.isfile(os.path.join(folder, "report", "run_00004_velocity.png")), "--run 4 was not drawn")
    check_numbers(folder)
    os.remove(os.path.join(folder, "summary.json"))
    os.remove(html_path)
    r = subprocess.run([cli, "report", folder], capture_output=True, text=True, timeout=120)
    check(r.returncode == 2, "missing summary.json: exit %d, expected 2" % r.returncode)
    check("summary.json" in r.stderr, "stderr does not name summary.json: " + r.stderr)
    check(not os.path.exists(html_path), "report.html written for bad input")
