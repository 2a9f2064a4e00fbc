"""Checks the folders the CLI smoke tests wrote (reads result files only).

usage: check_outputs.py OUT   (OUT holds small.json, verify/, particle/)
"""
import json
import os
import sys


def fail(msg):
    print("check_outputs: " + msg)
    sys.exit(1)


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
    for folder in ("verify", "particle"):
        leftovers = [f for f in os.listdir(os.path.join(out, folder)) if ".tmp" in f]
        if leftovers:
            fail("temporary files left behind: %s" % leftovers)
    print("check_outputs: ok")


if __name__ == "__main__":
    main(sys.argv[1])
