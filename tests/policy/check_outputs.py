"""Checks the folders the CLI smoke tests wrote (reads result files only).

usage: check_outputs.py OUT   (OUT holds small.json, verify/, particle/, certify/)
"""
import csv
import json
import os
import sys


def fail(msg):
    print("check_outputs: " + msg)
    sys.exit(1)


def check_certify(folder):
    """certify.json's fractions per axis, boxes.csv's columns and rows, the maps."""
    c = json.load(open(os.path.join(folder, "certify.json")))
    if set(c.get("axes", {})) != {"x", "y"}:
        fail("certify.json: axes must be x and y")
    states = {"x": ["pbar_x", "v_z_mps", "c_z_m", "omega_y_radps"],
              "y": ["pbar_y", "v_z_mps", "c_z_m", "omega_y_radps", "pbar_x"]}
    for ax, a in c["axes"].items():
        for key in ("safe_fraction", "violating_fraction", "undecided_fraction", "epsilon", "boxes", "wall_time_s",
                    "largest_nonsafe_region"):
            if key not in a:
                fail("certify.json: axes.%s lacks %s" % (ax, key))
        total = a["safe_fraction"] + a["violating_fraction"] + a["undecided_fraction"]
        if abs(total - 1) > 1e-9 or min(a["safe_fraction"], a["violating_fraction"], a["undecided_fraction"]) < 0:
            fail("certify.json: the fractions of %s do not add up to 1: %s" % (ax, total))
        if a["largest_nonsafe_region"]["boxes"] and "distance_from_equilibrium" not in a["largest_nonsafe_region"]:
            fail("certify.json: the largest region of %s has no distance from the equilibrium" % ax)
    with open(os.path.join(folder, "boxes.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
        header = rows and list(rows[0].keys())
    want = ["axis", "status"] + [s + e for s in states["x"] + ["pbar_y"] for e in ("_lo", "_hi")]
    if header != want:
        fail("boxes.csv: header %s, expected %s" % (header, want))
    for ax in ("x", "y"):
        mine = [r for r in rows if r["axis"] == ax]
        if len(mine) != c["axes"][ax]["boxes"]:
            fail("boxes.csv: %d rows of axis %s, certify.json says %d" % (len(mine), ax, c["axes"][ax]["boxes"]))
        for r in mine:
            if r["status"] not in ("safe", "violating", "undecided"):
                fail("boxes.csv: status %r" % r["status"])
            for s in states[ax]:
                if not float(r[s + "_lo"]) <= float(r[s + "_hi"]):
                    fail("boxes.csv: empty range of %s" % s)
            if abs(float(r["pbar_" + ax + "_lo"])) < c["axes"][ax]["epsilon"] and abs(float(r["pbar_" + ax + "_hi"])) < c["axes"][ax]["epsilon"]:
                fail("boxes.csv: a box inside the excluded set")
    if "certify_maps.png" not in c.get("plots", []) or os.path.getsize(os.path.join(folder, "certify_maps.png")) < 1000:
        fail("certify.json lists no certify_maps.png, or it is tiny")


def main(out):
    policy = json.load(open(os.path.join(out, "small.json")))
    if policy.get("format") != "interceptsim.mlp_policy" or set(policy["networks"]) != {"x", "y"}:
        fail("small.json is not a two-network policy file")
    for ax in ("x", "y"):
        ds = os.path.join(out, "datasets", "dataset_%s.csv" % ax)
        if not os.path.exists(ds):
            fail("missing " + ds)
        st = policy["training"][ax]["dataset"]
        if st["kept"] + st["excluded"] != st["sampled"]:
            fail("dataset counts of %s do not add up: %s" % (ax, st))
    v = json.load(open(os.path.join(out, "verify", "verify.json")))
    for key in ("violation_fraction", "samples", "largest_violation_region"):
        if set(v.get(key, {})) != {"x", "y"}:
            fail("verify.json: %s must have keys x and y" % key)
    for ax in ("x", "y"):
        if not 0.0 <= v["violation_fraction"][ax] <= 1.0:
            fail("violation fraction out of [0, 1]")
        if v["samples"][ax] != 200 * 200:
            fail("verify.json: samples[%s] = %s, expected 40000" % (ax, v["samples"][ax]))
    for png in v.get("plots", []):
        if os.path.getsize(os.path.join(out, "verify", png)) < 1000:
            fail("tiny PNG " + png)
    if "verify_maps.png" not in v.get("plots", []):
        fail("verify.json lists no verify_maps.png")
    p = json.load(open(os.path.join(out, "particle", "particle.json")))
    modes = sorted({r["c_z_mode"] for r in p["runs"]})
    if modes != ["fixed", "true"] or len(p["runs"]) != 12:
        fail("particle.json must hold six runs per c_z mode")
    for r in p["runs"]:
        for key in ("final_abs_px", "final_abs_py"):
            if not isinstance(r.get(key), float):
                fail("run %s lacks %s" % (r.get("index"), key))
        if not os.path.exists(os.path.join(out, "particle", r["csv"])):
            fail("missing trajectory " + r["csv"])
    if not os.path.exists(os.path.join(out, "particle", "particle_trajectories.png")):
        fail("missing particle_trajectories.png")
    check_certify(os.path.join(out, "certify"))
    for folder in ("verify", "particle", "certify"):
        leftovers = [f for f in os.listdir(os.path.join(out, folder)) if ".tmp" in f]
        if leftovers:
            fail("temporary files left behind: %s" % leftovers)
    print("check_outputs: ok")


if __name__ == "__main__":
    main(sys.argv[1])
