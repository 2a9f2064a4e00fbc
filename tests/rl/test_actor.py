"""The PyTorch actor built from paper_ibvs.json is the C++ paper_nn network, exactly."""
import json
import math

import numpy as np
import pytest
import torch

import interceptsim as isim
from isim_rl import actor as A

from conftest import PAPER_POLICY, write_scenario


def rows(n, seed):
    """Random (pbar_x, pbar_y, v_z, c_z) inside and well outside the clamp ranges."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-1.5, 1.5, n), rng.uniform(-1.5, 1.5, n),
                            rng.uniform(-5, 25, n), rng.uniform(-10, 90, n)])


def mean(actor, obs):
    with torch.no_grad():
        return actor(torch.from_numpy(np.asarray(obs, dtype=np.float64))).numpy()


def test_actor_equals_cpp_network_on_random_rows():
    actor = A.from_policy_json(PAPER_POLICY)
    r = rows(20000, 1)
    assert np.mean((r[:, 2] < 0.1) | (r[:, 2] > 15)) > 0.2 and np.mean((r[:, 3] < 0.5) | (r[:, 3] > 50)) > 0.2
    clamped = r.copy()
    clamped[:, 2] = np.clip(r[:, 2], 0.1, 15.0)  # PaperNnPolicy::Act's clamps (PaperNnParams defaults)
    clamped[:, 3] = np.clip(r[:, 3], 0.5, 50.0)
    ref = np.asarray(isim.PolicyFile(str(PAPER_POLICY)).command(clamped))
    got = mean(actor, r)
    assert got.dtype == np.float64 and got.shape == (len(r), 2)
    assert np.max(np.abs(got - ref)) <= 1e-12
    # and the clamps matter: unclamped inputs give other commands
    assert np.max(np.abs(np.asarray(isim.PolicyFile(str(PAPER_POLICY)).command(r)) - got)) > 1e-3


def test_actor_equals_env_policy_action_on_real_observations(tmp_path):
    actor = A.from_policy_json(PAPER_POLICY)
    env = isim.VectorInterceptEnv(write_scenario(tmp_path, distance="true"), 4, threads=1)
    obs, _ = env.reset(seed=11)
    seen, worst = 0, 0.0
    for _ in range(150):
        ref = env.policy_actions()
        worst = max(worst, float(np.max(np.abs(mean(actor, obs) - ref))))
        obs, _, _, _, _ = env.step(ref)
        seen += len(obs)
    assert seen == 600 and worst <= 1e-12
    env.close()


def test_random_init_same_architecture_seeded_and_different():
    lyap = A.from_policy_json(PAPER_POLICY, log_std_init=math.log(0.3))
    torch.manual_seed(123)
    before = torch.rand(1).item()
    torch.manual_seed(123)
    r1 = A.random_init(lyap, seed=5)
    assert torch.rand(1).item() == before  # the global RNG is untouched
    r2, r3 = A.random_init(lyap, seed=5), A.random_init(lyap, seed=6)
    s1, s2, s3, sl = r1.state_dict(), r2.state_dict(), r3.state_dict(), lyap.state_dict()
    assert list(s1) == list(sl) and all(s1[k].shape == sl[k].shape for k in s1)
    assert all(torch.equal(s1[k], s2[k]) for k in s1)
    assert any(not torch.equal(s1[k], s3[k]) for k in s1 if "body" in k)
    assert any(not torch.equal(s1[k], sl[k]) for k in s1 if "body" in k)
    for k in s1:  # normalisation buffers and log_std carried over
        if "offset" in k or "scale" in k or k == "log_std":
            assert torch.equal(s1[k], sl[k])
    assert math.isclose(float(r1.log_std[0].exp()), 0.3)


def test_distribution_is_gaussian_around_the_mean():
    actor = A.from_policy_json(PAPER_POLICY, log_std_init=math.log(0.7))
    obs = torch.from_numpy(rows(5, 2))
    d = actor.distribution(obs)
    assert torch.equal(d.mean, actor(obs)) and torch.allclose(d.stddev, torch.full((5, 2), 0.7, dtype=torch.float64))
    assert sum(p.numel() for p in actor.parameters()) == 2 * (3 * 16 + 16 + 2 * (16 * 16 + 16) + 16 + 1) + 2


def test_bad_policy_files(tmp_path):
    with pytest.raises(FileNotFoundError):
        A.from_policy_json(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="malformed"):
        A.from_policy_json(bad)
    doc = json.loads(PAPER_POLICY.read_text())
    doc["networks"]["y"]["input_names"] = ["pbar_x", "v_z_mps", "c_z_m"]
    bad.write_text(json.dumps(doc))
    with pytest.raises(ValueError, match="network 'y' must map"):
        A.from_policy_json(bad)
