#!/usr/bin/python3
"""Checks the videos of `interceptsim fly ... --video`: H.264 (yuv420p), the expected size, and
one frame per camera capture of the run (t_end * rate + 1, +-1), for both files.

usage: check_video.py FLY_OUT_DIR ONBOARD.mp4 CAMERA_RATE_HZ WIDTH HEIGHT CHASE_WIDTH CHASE_HEIGHT
"""
import json
import math
import os
import subprocess
import sys


def probe(path):
    out = subprocess.run(
        ["ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames", "-show_entries",
         "stream=codec_name,width,height,pix_fmt,nb_read_frames", "-of", "json", path],
        check=True, capture_output=True, text=True).stdout
    return json.loads(out)["streams"][0]


def main():
    out_dir, onboard = sys.argv[1], sys.argv[2]
    rate = float(sys.argv[3])
    sizes = [(int(sys.argv[4]), int(sys.argv[5])), (int(sys.argv[6]), int(sys.argv[7]))]
    with open(os.path.join(out_dir, "result.json"), encoding="utf-8") as f:
        t_end = json.load(f)["t_end_s"]
    expected = math.floor(t_end * rate + 1e-9) + 1
    chase = onboard[:-len(".mp4")] + "_chase.mp4"
    failures = []
    for path, (w, h) in zip([onboard, chase], sizes):
        s = probe(path)
        frames = int(s["nb_read_frames"])
        print(f"{path}: {s['codec_name']} {s['width']}x{s['height']} {s['pix_fmt']} {frames} frames "
              f"(expected {expected} +- 1 for t_end {t_end} s at {rate} Hz)")
        if s["codec_name"] != "h264":
            failures.append(f"{path}: codec {s['codec_name']}, expected h264")
        if s["pix_fmt"] != "yuv420p":
            failures.append(f"{path}: pixel format {s['pix_fmt']}, expected yuv420p (browser playable)")
        if (s["width"], s["height"]) != (w, h):
            failures.append(f"{path}: size {s['width']}x{s['height']}, expected {w}x{h}")
        if abs(frames - expected) > 1:
            failures.append(f"{path}: {frames} frames, expected {expected} +- 1")
    partial = [n for n in os.listdir(os.path.dirname(os.path.abspath(onboard))) if ".partial." in n]
    if partial:
        failures.append(f"temporary files left behind: {partial}")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
