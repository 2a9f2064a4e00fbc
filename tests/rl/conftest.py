"""Shared paths and scenarios for the isim_rl tests (learning/rl; set by ctest, see CMakeLists.txt)."""
import os
import pathlib

import numpy as np
import pytest
import torch

torch.set_num_threads(1)  # the machine is shared; the networks are tiny

SOURCE = pathlib.Path(os.environ.get("ISIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("ISIM_CLI", "")
PAPER_POLICY = SOURCE / "policy" / "networks" / "paper_ibvs.json"

PAPER = SOURCE / "scenarios" / "paper_balloon_15ms.yaml"


def write_scenario(directory, name="rl_short", duration=12, policy=PAPER_POLICY, distance="fixed"):
    """The shipped paper scenario (static balloon, oracle sensor, paper_nn) with its vehicle and
    policy file given by absolute path, and the duration and distance source changed."""
    text = PAPER.read_text()
    for old, new in (("name: paper_balloon_15ms", f"name: {name}"),
                     ("vehicle: vehicles/paper_quad.yaml", f"vehicle: {SOURCE}/scenarios/vehicles/paper_quad.yaml"),
                     ("duration_s: 12", f"duration_s: {duration}"),
                     ("distance: {source: fixed,", f"distance: {{source: {distance},"),
                     ("policy_file: policy/networks/paper_ibvs.json", f"policy_file: {policy}")):
        assert text.count(old) == 1, f"{PAPER} changed: no unique {old!r}"
        text = text.replace(old, new)
    p = pathlib.Path(directory) / (name + ".yaml")
    p.write_text(text)
    return p


@pytest.fixture
def scenario(tmp_path):
    return write_scenario(tmp_path)


def ppo_batch(obs, seed, actor):
    """A PPO batch on observations `obs` (rows): the actor's sampled actions, old log-probabilities
    a little off the current policy (so that ratios leave the clip range), random advantages and
    returns; (obs, act, logp_old, adv, ret)."""
    rng = np.random.default_rng(seed)
    n = len(obs)
    with torch.no_grad():
        dist = actor.distribution(torch.from_numpy(obs))
        act = dist.sample().numpy()
        logp = dist.log_prob(torch.from_numpy(act)).sum(-1).numpy()
    return obs, act, logp + rng.normal(scale=0.3, size=n), rng.normal(size=n), rng.normal(size=n)
