"""End-to-end check of a report on a real campaign of a shipped scenario (issue 7, acceptance
1-3): written by `interceptsim batch ... --videos 3`, `verify`, `particle` and `report`.

usage: <build>/venv/bin/python e2e_check.py CAMPAIGN_DIR   (exit 77: skipped, no chromium)

- every <img>/<video> reference of report.html resolves to a non-empty file inside the folder,
  and the campaign, per-run (best, median, worst) and method figures are all there;
- the summary numbers printed match runs.csv (computed here);
- the six videos are H.264 with the sizes videos/index.json lists and one frame per camera
  capture of their run (t_end from runs.csv, ± 1);
- headless Chromium loads the page: no broken image, every video has a duration > 0.
"""
import csv
import json
import os
import re
import subprocess
import sys

import report_test as rt  # beside this file: Python puts the script's folder on sys.path

SKIP = 77  # ctest's SKIP_RETURN_CODE

CAMPAIGN_FIGURES = ["miss_histogram.png", "miss_cdf.png", "impact_points.png", "pbar_bundle.png",
                    "time_to_closest.png", "terminations.png", "verify/verify_maps.png",
                    "particle/particle_trajectories.png"]


def probe(path):
    out = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames", "-show_entries",
                          "stream=codec_name,width,height,nb_read_frames", "-of", "json", path],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["streams"][0]


def main(folder):
    folder = os.path.abspath(folder)
    page = rt.parse(os.path.join(folder, "report.html"))
    for tag, src in page.links:
        rt.check(not re.match(r"^[a-z]+:", src) and not src.startswith("/"), "<%s src=%s> is not relative" % (tag, src))
        path = os.path.join(folder, src)
        rt.check(os.path.isfile(path) and os.path.getsize(path) > 0, "<%s src=%s> does not resolve" % (tag, src))
    imgs = {src for tag, src in page.links if tag == "img"}
    per_run = ["run_%05d_%s.png" % (i, k) for i in rt.selected_runs(folder) for k in ("velocity", "image", "trajectory")]
    missing = sorted({"report/" + f for f in CAMPAIGN_FIGURES + per_run} - imgs)
    rt.check(not missing, "figures missing from report.html: %s" % missing)
    rt.check_numbers(folder)

    index = json.load(open(os.path.join(folder, "videos", "index.json")))["videos"]
    rt.check([v["label"] for v in index] == ["best", "median", "worst"], "video labels %s" % index)
    want_runs = rt.selected_runs(folder)
    rt.check([v["run"] for v in index] == want_runs, "video runs %s, runs.csv gives %s" % ([v["run"] for v in index], want_runs))
    shown = {src for tag, src in page.links if tag in ("video", "source")}

    t_end = {int(r["run"]): float(r["t_end_s"]) for r in csv.DictReader(open(os.path.join(folder, "runs.csv")))}
    for v in index:
        # One frame per camera capture of the run (played at the camera rate: no --video-fps).
        want = int(t_end[v["run"]] * v["fps"] + 1e-9) + 1
        rt.check(abs(v["frames"] - want) <= 1, "run %d: %d frames, %d captures in %.3f s" % (v["run"], v["frames"], want, t_end[v["run"]]))
        for key, (w, h) in (("onboard", (v["width"], v["height"])), ("chase", (v["chase_width"], v["chase_height"]))):
            rt.check(v[key] in shown, "%s not embedded in report.html" % v[key])
            s = probe(os.path.join(folder, v[key]))
            print("%s: %s %dx%d %s frames" % (v[key], s["codec_name"], s["width"], s["height"], s["nb_read_frames"]))
            rt.check(s["codec_name"] == "h264", "%s: codec %s" % (v[key], s["codec_name"]))
            rt.check((s["width"], s["height"]) == (w, h), "%s: size %dx%d" % (v[key], s["width"], s["height"]))
            rt.check(abs(int(s["nb_read_frames"]) - v["frames"]) <= 1, "%s: %s frames, index says %d" % (v[key], s["nb_read_frames"], v["frames"]))

    exe = rt.chromium_binary()
    if not exe:
        print("chromium not installed: headless check skipped")
        return SKIP
    profile = rt.fresh(os.path.join(folder, "..", "chromium_profile_e2e"))
    r = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--user-data-dir=" + profile,
                        "--virtual-time-budget=10000", "--dump-dom", "file://" + os.path.join(folder, "report.html")],
                       capture_output=True, text=True, timeout=120)
    m = re.search(r"<body([^>]*)>", r.stdout)
    rt.check(m, "no <body> in chromium's DOM dump (exit %d)" % r.returncode)
    attrs = dict(re.findall(r'([\w-]+)="([^"]*)"', m.group(1)))
    print("body attributes:", attrs)
    rt.check(attrs.get("data-images-total") == str(len(imgs)), "images_total %s, page has %d" % (attrs.get("data-images-total"), len(imgs)))
    rt.check(attrs.get("data-images-broken") == "0", "broken images: %s" % attrs.get("data-images-broken"))
    durations = attrs.get("data-video-durations", "").split(",")
    rt.check(attrs.get("data-videos-total") == "6" and len(durations) == 6, "videos: %s" % attrs)
    for d, v in zip(durations, [x for v in index for x in (v, v)]):
        rt.check(re.match(r"^\d+(\.\d+)?$", d) and abs(float(d) - v["frames"] / v["fps"]) < 0.25,
                 "video duration %s, expected %.1f s" % (d, v["frames"] / v["fps"]))
    print("ok")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1]))
    except rt.Failure as e:
        print("FAIL:", e)
        sys.exit(1)
