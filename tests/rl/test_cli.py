"""python3 -m isim_rl: train writes curve.csv, actor.pt, policy.json; bad input exits 2."""
import csv
import json
import os
import subprocess
import sys

import numpy as np
import torch

import interceptsim as isim
from isim_rl import actor as A
from isim_rl.__main__ import main

from conftest import PAPER_POLICY
from test_actor import mean, rows


def cli(*args):
    return subprocess.run([sys.executable, "-m", "isim_rl", *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))


def test_train_writes_curve_actor_and_policy(scenario, tmp_path):
    out = tmp_path / "run"
    p = cli("train", "--scenario", scenario, "--init", "lyapunov", "--steps", 1024, "--seed", 2, "--out", out,
            "--eval-every", 512, "--eval-episodes", 4, "--num-envs", 4, "--rollout-steps", 64, "--update-epochs", 2,
            "--env-threads", 1, "--no-progress")
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""  # --no-progress
    with open(out / "curve.csv") as f:
        curve = list(csv.DictReader(f))
    assert [int(r["env_steps"]) for r in curve] == [0, 256, 512, 768, 1024]
    evaluated = [r["env_steps"] for r in curve if r["eval_success_rate"] != ""]
    assert evaluated == ["0", "512", "1024"]
    assert all(0 <= float(r["eval_success_rate"]) <= 1 for r in curve if r["eval_success_rate"])
    assert all(float(r["value_loss"]) >= 0 for r in curve[1:])
    saved = torch.load(out / "actor.pt")
    actor = A.from_policy_json(PAPER_POLICY)
    actor.load_state_dict(saved["actor"])
    r = rows(1000, 4)
    r[:, 2], r[:, 3] = np.clip(r[:, 2], 0.1, 15), np.clip(r[:, 3], 0.5, 50)
    assert np.max(np.abs(np.asarray(isim.PolicyFile(str(out / "policy.json")).command(r)) - mean(actor, r))) <= 1e-12
    doc = json.loads((out / "policy.json").read_text())
    assert doc["training"]["init"] == "lyapunov" and doc["training"]["env_steps"] == 1024
    final = json.loads(p.stdout)["final_eval"]
    assert final["success_rate"] == float(curve[-1]["eval_success_rate"])
    p = cli("eval", "--scenario", scenario, "--policy", out / "policy.json", "--episodes", 4)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["episodes"] == 4


def run_main(args, capsys):
    """main() in this process (no torch import per case): (status, stderr)."""
    try:
        status = main([str(a) for a in args])
    except SystemExit as e:  # argparse's usage errors
        status = e.code
    return status, capsys.readouterr().err


def test_bad_arguments_exit_2(scenario, tmp_path, capsys):
    base = ["train", "--scenario", scenario, "--init", "random", "--steps", 100, "--seed", 1, "--out", tmp_path / "o"]
    cases = [
        (["train", "--scenario", tmp_path / "none.yaml", *base[3:]], "scenario not found"),
        ([*base[:4], "xavier", *base[5:]], "invalid choice"),
        (base[:-2], "--out"),
        ([*base, "--policy-file", tmp_path / "none.json"], "policy file not found"),
        ([*base[:6], -5, *base[7:]], "--steps"),
        ([*base, "--num-envs", 0], "num_envs"),
        ([*base, "--actor-lr", "fast"], "invalid float"),
    ]
    bad_scenario = tmp_path / "bad.yaml"
    bad_scenario.write_text("name: x\npolicy: {type: nonsense}\n")
    cases.append((["train", "--scenario", bad_scenario, *base[3:]], "bad.yaml"))
    bad_policy = tmp_path / "bad.json"
    bad_policy.write_text("[]")
    cases.append(([*base, "--policy-file", bad_policy], "not an InterceptSim policy file"))
    for args, message in cases:
        status, err = run_main(args, capsys)
        assert status == 2, (args, err)
        assert message in err, (args, err)
    assert not (tmp_path / "o").exists()
    p = cli(*cases[0][0])  # and the process's exit status
    assert p.returncode == 2 and "scenario not found" in p.stderr
