"""to_policy_json: the exported file is the actor (C++ loader), keeps problem/config, and flies."""
import json
import math
import subprocess

import numpy as np
import pytest
import torch

import interceptsim as isim
from isim_rl import actor as A

from conftest import CLI, PAPER_POLICY, write_scenario
from test_actor import mean, rows


def perturbed(seed):
    actor = A.from_policy_json(PAPER_POLICY)
    g = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for p in actor.parameters():
            p.add_(0.01 * torch.randn(p.shape, generator=g, dtype=torch.float64))
    return actor


def test_round_trip_through_the_cpp_loader(tmp_path):
    actor = perturbed(1)
    out = tmp_path / "ft.json"
    doc = A.to_policy_json(actor, PAPER_POLICY, out, training={"note": "test"})
    template = json.loads(PAPER_POLICY.read_text())
    written = json.loads(out.read_text())
    assert written == doc
    assert written["problem"] == template["problem"] and written["config"] == template["config"]
    assert written["training"]["method"] == "ppo_finetune" and written["training"]["note"] == "test"
    assert written["training"]["template_training"] == template["training"]
    assert written["networks"]["x"]["layers"][0]["weight"] != template["networks"]["x"]["layers"][0]["weight"]
    r = rows(5000, 3)
    c = r.copy()
    c[:, 2], c[:, 3] = np.clip(r[:, 2], 0.1, 15), np.clip(r[:, 3], 0.5, 50)
    ref = np.asarray(isim.PolicyFile(str(out)).command(c))
    assert np.max(np.abs(ref - mean(actor, r))) <= 1e-12
    # and reading it back gives the same actor
    again = A.from_policy_json(out)
    assert np.max(np.abs(mean(again, r) - mean(actor, r))) == 0.0


def test_exported_file_flies_and_hits(tmp_path):
    out = tmp_path / "ft.json"
    A.to_policy_json(perturbed(2), PAPER_POLICY, out)
    result, traj = isim.fly(write_scenario(tmp_path, "flies", policy=out), seed=1)
    assert result["termination"] == "hit", result
    base, _ = isim.fly(write_scenario(tmp_path, "base"), seed=1)
    assert result["miss_distance_m"] != base["miss_distance_m"]  # it flew the exported weights


def test_non_finite_weights_are_not_written(tmp_path):
    actor = A.from_policy_json(PAPER_POLICY)
    with torch.no_grad():
        actor.net_y.linears()[1].weight[0, 0] = math.nan
    with pytest.raises(ValueError, match="non-finite"):
        A.to_policy_json(actor, PAPER_POLICY, tmp_path / "nan.json")
    assert not (tmp_path / "nan.json").exists()


@pytest.mark.skipif(not CLI, reason="ISIM_CLI (the interceptsim binary) not set")
def test_exported_file_passes_interceptsim_verify(tmp_path):
    out = tmp_path / "ft.json"
    A.to_policy_json(perturbed(3), PAPER_POLICY, out)
    p = subprocess.run([CLI, "verify", str(out), "--out", str(tmp_path / "v"), "--no-plots", "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "v" / "verify.json").exists()
