"""Writes policy files that `interceptsim certify` must refuse (exit 2, file and key named).

usage: make_bad_policies.py SHIPPED_POLICY OUT_DIR
  OUT_DIR/nonfinite_weight.json  a weight that is null (what a non-finite number becomes in JSON)
  OUT_DIR/nan_weight.json        a weight written as NaN (Python's json for a non-finite float)
  OUT_DIR/other_problem.json     a problem certify has no bounding of D for
"""
import copy
import json
import os
import sys


def main(shipped, out):
    os.makedirs(out, exist_ok=True)
    doc = json.load(open(shipped))
    bad = copy.deepcopy(doc)
    bad["networks"]["x"]["layers"][1]["weight"][3][2] = None
    json.dump(bad, open(os.path.join(out, "nonfinite_weight.json"), "w"))
    bad = copy.deepcopy(doc)
    bad["networks"]["y"]["layers"][0]["bias"][5] = float("nan")
    json.dump(bad, open(os.path.join(out, "nan_weight.json"), "w"))
    bad = copy.deepcopy(doc)
    bad["problem"]["name"] = "toy"
    json.dump(bad, open(os.path.join(out, "other_problem.json"), "w"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
