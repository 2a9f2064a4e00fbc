"""PPO: GAE against hand-computed values, the truncation bootstrap, and seeded smoke runs."""
import math

import pytest
import numpy as np
import torch

from isim_rl import actor as A
from isim_rl import ppo

from conftest import PAPER_POLICY, write_scenario

TIMING = ("steps_per_s", "wall_s", "rollout_s")  # clocks, not results


def test_gae_hand_computed():
    # gamma 0.9, lambda 0.8; env 0 runs on, env 1's episode ends at t = 1.
    # deltas: t2: 3 + 0.9*2 - 1.5 = 3.3; t1: 2 + 0.9*1.5 - 1 = 2.35 (env 1: 2 - 1 = 1); t0: 1 + 0.9*1 - 0.5 = 1.4
    # env 0: A2 = 3.3, A1 = 2.35 + 0.72*3.3 = 4.726, A0 = 1.4 + 0.72*4.726 = 4.80272
    # env 1: A2 = 3.3, A1 = 1.0 (nothing flows back across the end), A0 = 1.4 + 0.72*1.0 = 2.12
    rewards = np.array([[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    values = np.array([[0.5, 0.5], [1.0, 1.0], [1.5, 1.5]])
    dones = np.array([[False, False], [False, True], [False, False]])
    adv, ret = ppo.gae(rewards, values, dones, np.array([2.0, 2.0]), 0.9, 0.8)
    np.testing.assert_allclose(adv, [[4.80272, 2.12], [4.726, 1.0], [3.3, 3.3]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(ret, adv + values, rtol=0, atol=0)
    # gamma = lambda = 1: returns are the Monte-Carlo sums (+ the bootstrap value where running on)
    _, ret = ppo.gae(rewards, values, dones, np.array([2.0, 2.0]), 1.0, 1.0)
    np.testing.assert_allclose(ret, [[8.0, 3.0], [7.0, 2.0], [5.0, 5.0]], rtol=0, atol=1e-12)
    # lambda = 0: one-step TD errors
    adv, _ = ppo.gae(rewards, values, dones, np.array([2.0, 2.0]), 0.9, 0.0)
    np.testing.assert_allclose(adv, [[1.4, 1.4], [2.35, 1.0], [3.3, 3.3]], rtol=0, atol=1e-12)


def test_truncated_episodes_are_bootstrapped_terminated_not():
    final = np.array([None, None, None, None], dtype=object)
    final[0], final[1], final[2] = np.array([1.0, 2.0]), np.array([10.0, 0.0]), np.array([5.0, 5.0])
    mask = np.array([True, True, True, False])
    infos = {"final_obs": final, "_final_obs": mask}
    terminated = np.array([False, True, True, False])
    truncated = np.array([True, False, True, False])
    critic = lambda x: x.sum(-1)  # V(s) = sum of the entries
    r = ppo.bootstrap_truncated(np.array([1.0, 1.0, 1.0, 1.0]), terminated, truncated, infos, critic, 0.5)
    np.testing.assert_array_equal(r, [1.0 + 0.5 * 3.0, 1.0, 1.0, 1.0])
    r = ppo.bootstrap_truncated(np.array([1.0, 2.0, 3.0, 4.0]), terminated, truncated, {}, critic, 0.5)
    np.testing.assert_array_equal(r, [1.0, 2.0, 3.0, 4.0])


def small(seed, **kw):
    cfg = dict(total_steps=2048, num_envs=4, rollout_steps=128, update_epochs=3, minibatches=4,
               seed=seed, env_threads=1, progress=False, critic_warmup_updates=0, guard_every=0)
    cfg.update(kw)
    return ppo.PPOConfig(**cfg)


def run(scenario, cfg, init="lyapunov"):
    actor = A.from_policy_json(PAPER_POLICY, log_std_init=math.log(cfg.init_std))
    if init == "random":
        actor = A.random_init(actor, cfg.seed)
    actor, critic, history = ppo.train(scenario, actor, cfg)
    return actor, critic, [{k: v for k, v in h.items() if k not in TIMING} for h in history]


def test_ppo_smoke_reproducible_and_finite(scenario):
    a1, c1, h1 = run(scenario, small(7))
    a2, c2, h2 = run(scenario, small(7))
    assert len(h1) == 4 and h1[-1]["env_steps"] == 2048
    assert h1 == h2
    assert all(torch.equal(a1.state_dict()[k], a2.state_dict()[k]) for k in a1.state_dict())
    assert all(torch.equal(c1.state_dict()[k], c2.state_dict()[k]) for k in c1.state_dict())
    for h in h1:
        for k in ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "std_mean"):
            assert math.isfinite(h[k]), (k, h)
    assert sum(h["episodes"] for h in h1) >= 8  # episodes ended and were counted
    lyap = A.from_policy_json(PAPER_POLICY)
    assert any(not torch.equal(a1.state_dict()[k], lyap.state_dict()[k]) for k in lyap.state_dict() if "body" in k)
    _, _, h3 = run(scenario, small(8))
    assert h3 != h1


def test_truncated_scenario_and_random_init(tmp_path):
    scenario = write_scenario(tmp_path, "rl_trunc", duration=3)  # ends at 3 s, long before contact
    _, _, h = run(scenario, small(3, total_steps=1024), init="random")
    assert sum(x["episodes"] for x in h) > 0 and all(x["train_success_rate"] in (None, 0.0) for x in h)
    assert all(math.isfinite(x["value_loss"]) for x in h)


def test_critic_warmup_keeps_the_actor(scenario):
    cfg = small(4, total_steps=1024, critic_warmup_updates=2)
    actor, _, h = run(scenario, cfg)
    lyap = A.from_policy_json(PAPER_POLICY, log_std_init=math.log(cfg.init_std))
    assert len(h) == 2
    assert all(torch.equal(actor.state_dict()[k], lyap.state_dict()[k]) for k in lyap.state_dict())


def test_the_normalized_action_space_learns_as_the_physical_one(tmp_path):
    """The trainer's default (normalised) action space is an affine change of variables of the
    physical one: the same first rollout and update, to the rounding of a / scale * scale."""
    scenario = write_scenario(tmp_path, duration=6)
    results = {}
    for space in ("normalized", "physical"):
        cfg = ppo.PPOConfig(total_steps=512, num_envs=4, rollout_steps=128, update_epochs=2, minibatches=4,
                            seed=5, env_threads=1, progress=False, action_space=space, critic_warmup_updates=0,
                            guard_every=0)
        actor = A.from_policy_json(PAPER_POLICY, math.log(0.5))
        _, _, history = ppo.train(scenario, actor, cfg)
        results[space] = (history[0], [p.detach().clone() for p in actor.parameters()])
    (hn, pn), (hp, pp) = results["normalized"], results["physical"]
    for k in ("policy_loss", "value_loss", "approx_kl"):
        assert hn[k] == pytest.approx(hp[k], rel=1e-6, abs=1e-9), k
    for a, b in zip(pn, pp):
        np.testing.assert_allclose(a.numpy(), b.numpy(), rtol=0, atol=1e-8)


def test_env_action_maps_into_the_environments_space():
    class Env:
        action_scale = np.array([10.0, 10.0])
        action_normalized = True
    a = np.array([[5.0, -25.0], [0.0, 10.0]])
    np.testing.assert_array_equal(ppo.env_action(Env())(a), [[0.5, -1.0], [0.0, 1.0]])
    Env.action_normalized = False
    np.testing.assert_array_equal(ppo.env_action(Env())(a), [[5.0, -10.0], [0.0, 10.0]])
