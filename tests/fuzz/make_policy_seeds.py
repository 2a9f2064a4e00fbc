#!/usr/bin/env python3
"""Writes the policy_json seed corpus (tests/fuzz/corpus/policy_json/) from the shipped network.

The shipped file as it is (47 kB; replayed whole, longer than the fuzzing runs' -max_len), then
small variants a fuzzer would take long to find by mutation:
a valid file with tiny networks (the general evaluator, not the fixed 3-16-16-16-1 path) and
one defect per file (each must be refused with an InputError).
Usage: python3 tests/fuzz/make_policy_seeds.py   (from the source tree's root)
"""
import copy
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus", "policy_json")
shipped_path = os.path.join(ROOT, "policy", "networks", "paper_ibvs.json")
with open(shipped_path, "rb") as f:
    shipped_text = f.read()
shipped = json.loads(shipped_text)


def tiny_network(name, pbar):
    return {
        "name": name, "input_names": [pbar, "v_z_mps", "c_z_m"], "output_names": ["v_" + name + "_mps"],
        "activation": "tanh", "output_activation": "identity", "hidden_layers": [2],
        "input_offset": [0.0, 7.55, 25.25], "input_scale": [1.0, 7.45, 24.75],
        "output_offset": [0.1], "output_scale": [30.0],
        "layers": [{"in": 3, "out": 2, "weight": [[0.5, -0.25, 0.125], [-1.0, 2.0, 0.0]], "bias": [0.0, 0.5]},
                   {"in": 2, "out": 1, "weight": [[1.5, -0.75]], "bias": [0.25]}],
    }


tiny = {"format": shipped["format"], "version": shipped["version"], "problem": shipped["problem"],
        "config": shipped["config"], "networks": {"x": tiny_network("x", "pbar_x"), "y": tiny_network("y", "pbar_y")},
        "training": {}}


def variant(fn):
    d = copy.deepcopy(tiny)
    fn(d)
    return d


def fixed_shape_network(name, pbar):
    """The paper's 3-16-16-16-1 shape (the evaluator's fixed-size path) with short numbers."""
    n = tiny_network(name, pbar)
    n["hidden_layers"] = [16, 16, 16]
    sizes = [3, 16, 16, 16, 1]
    n["layers"] = [{"in": sizes[l], "out": sizes[l + 1],
                    "weight": [[((r * 7 + c * 3) % 5 - 2) / 4 for c in range(sizes[l])] for r in range(sizes[l + 1])],
                    "bias": [((r % 3) - 1) / 2 for r in range(sizes[l + 1])]} for l in range(4)]
    return n


fixed = dict(tiny, networks={"x": fixed_shape_network("x", "pbar_x"), "y": fixed_shape_network("y", "pbar_y")})

seeds = {
    "tiny_valid.json": tiny,
    "fixed_shape_valid.json": fixed,
    "tiny_no_config.json": variant(lambda d: (d.pop("config"), d.pop("problem"), d.pop("training"))),
    "bad_version.json": variant(lambda d: d.update(version=2)),
    "bad_format.json": variant(lambda d: d.update(format="other")),
    "no_networks.json": variant(lambda d: d.update(networks={})),
    "wrong_name.json": variant(lambda d: d["networks"]["x"].update(name="y")),
    "ragged_weight.json": variant(lambda d: d["networks"]["x"]["layers"][0]["weight"][1].pop()),
    "width_mismatch.json": variant(lambda d: d["networks"]["y"]["layers"][1].update(weight=[[1.0, 2.0, 3.0]])),
    "zero_scale.json": variant(lambda d: d["networks"]["x"].update(input_scale=[1.0, 0.0, 1.0])),
    "three_outputs.json": variant(lambda d: d["networks"]["x"].update(output_names=["a", "b", "c"])),
    "other_problem.json": variant(lambda d: d["problem"].update(name="other")),
    "bad_config.json": variant(lambda d: d["config"]["problem"].update(eta=-1.0)),
}

os.makedirs(OUT, exist_ok=True)
with open(os.path.join(OUT, "paper_ibvs.json"), "wb") as f:
    f.write(shipped_text)
for name, doc in seeds.items():
    with open(os.path.join(OUT, name), "w") as f:  # compact: the fuzzer's inputs stay short
        json.dump(doc, f, separators=(",", ":"), sort_keys=True)
        f.write("\n")
with open(os.path.join(OUT, "not_json.json"), "w") as f:
    f.write('{"format": "interceptsim.mlp_policy", "version": 1, "networks": {"x": [1, 2,\n')
print("wrote", len(seeds) + 2, "seeds to", OUT)
