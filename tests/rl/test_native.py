"""isim_rl._native, the C++ PPO kernels, against PyTorch (an independent implementation of the
same networks, loss, autograd and Adam): the actor's mean, the critic's values and the Gaussian
log-probabilities on random observations; whole PPO updates (critic warm-up and full, with and
without advantage normalisation, with an entropy bonus) from the same weights on the same batch
and permutations; the same numbers on one thread and on two; training with either backend from
the same seed draws the same first actions."""
import copy
import math

import numpy as np
import pytest
import torch

import interceptsim
from isim_rl import actor as actor_mod, evaluate, native, ppo
from conftest import PAPER_POLICY, ppo_batch, write_scenario

pytestmark = pytest.mark.skipif(not native.AVAILABLE, reason="isim_rl._native was not built")


def paper_actor():
    return actor_mod.from_policy_json(PAPER_POLICY, math.log(0.5))


def observations(n, seed):
    rng = np.random.default_rng(seed)
    # p̄ in the field of view; v_z and c_z also outside the clamp ranges [0.1, 15] and [0.5, 50]
    return np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-0.6, 0.6, n), rng.uniform(-2, 17, n),
                            rng.uniform(-5, 60, n)])


def test_forward_passes_and_log_probabilities_equal_pytorchs():
    torch.manual_seed(1)
    actor = paper_actor()
    critic = ppo.Critic(4, (64, 64), *ppo.observation_scales(4))
    obs = observations(500, 2)
    with torch.no_grad():
        mean = actor(torch.from_numpy(obs)).numpy()
        values = critic(torch.from_numpy(obs)).numpy()
    np.testing.assert_allclose(native.actor_mean(actor, obs), mean, rtol=0, atol=1e-12)
    np.testing.assert_allclose(native.mean_function(actor)(obs), mean, rtol=0, atol=1e-12)
    learner = native.learner(actor, critic, ppo.PPOConfig())
    np.testing.assert_allclose(learner.values(obs), values, rtol=0, atol=1e-12)
    act = mean + np.random.default_rng(3).normal(size=mean.shape)
    with torch.no_grad():
        logp = actor.distribution(torch.from_numpy(obs)).log_prob(torch.from_numpy(act)).sum(-1).numpy()
    np.testing.assert_allclose(native.gaussian_log_prob(mean, actor.log_std.detach().numpy(), act), logp,
                               rtol=0, atol=1e-12)


def batch(n, seed, actor):
    return ppo_batch(observations(n, seed), seed, actor)


@pytest.mark.parametrize("train_actor, normalize, entropy_coef", [(False, True, 0.0), (True, True, 0.01),
                                                                  (True, False, 0.0)])
def test_a_ppo_update_equals_pytorchs(train_actor, normalize, entropy_coef):
    torch.manual_seed(4)
    actor = paper_actor()
    critic = ppo.Critic(4, (64, 64), *ppo.observation_scales(4))
    cfg = ppo.PPOConfig(update_epochs=3, minibatches=4, normalize_advantages=normalize, entropy_coef=entropy_coef)
    data = batch(512, 5, actor)
    perms = [torch.randperm(512) for _ in range(cfg.update_epochs)]
    a1, c1 = copy.deepcopy(actor), copy.deepcopy(critic)
    opt = torch.optim.Adam([{"params": a1.parameters(), "lr": cfg.actor_lr},
                            {"params": c1.parameters(), "lr": cfg.critic_lr}], eps=1e-5)
    expected = ppo._torch_update(a1, c1, opt, cfg, *(torch.from_numpy(x) for x in data), perms, train_actor)
    a2, c2 = copy.deepcopy(actor), copy.deepcopy(critic)
    learner = native.learner(a2, c2, cfg)
    got = learner.update(*data, torch.stack(perms).numpy(), cfg.minibatches, train_actor)
    native.load_actor(a2, learner.actor())
    native.load_critic(c2, learner.critic())
    for k, v in expected.items():
        assert got[k] == pytest.approx(v, rel=1e-9, abs=1e-12), k
    assert got["clip_fraction"] > 0  # the clipped branch was exercised
    for p, q in zip(list(a1.parameters()) + list(c1.parameters()), list(a2.parameters()) + list(c2.parameters())):
        np.testing.assert_allclose(q.detach().numpy(), p.detach().numpy(), rtol=1e-9, atol=1e-12)
    moved = max((p - q).abs().max().item() for p, q in zip(a1.parameters(), actor.parameters()))
    assert (moved > 1e-6) == train_actor  # warm-up leaves the actor as it was, to the bit
    if not train_actor:
        for p, q in zip(a2.parameters(), actor.parameters()):
            assert torch.equal(p, q)


def test_one_and_two_update_threads_give_the_same_numbers():
    torch.manual_seed(6)
    actor = paper_actor()
    critic = ppo.Critic(4, (64, 64), *ppo.observation_scales(4))
    data = batch(1024, 7, actor)
    perms = torch.stack([torch.randperm(1024) for _ in range(4)]).numpy()
    results = []
    for threads in (1, 2):
        learner = native.learner(actor, critic, ppo.PPOConfig(update_threads=threads))
        stats = learner.update(*data, perms, 4, True)
        results.append((stats, learner.actor(), learner.critic()))
    (s1, a1, c1), (s2, a2, c2) = results
    assert s1 == s2
    for w1, w2 in zip(a1["x"]["weights"] + a1["y"]["weights"] + c1["weights"],
                      a2["x"]["weights"] + a2["y"]["weights"] + c2["weights"]):
        np.testing.assert_array_equal(w1, w2)


def test_both_backends_train_alike_from_the_same_seed(tmp_path):
    scenario = write_scenario(tmp_path, duration=6)
    histories = {}
    for backend in ("native", "torch"):
        cfg = ppo.PPOConfig(total_steps=1024, num_envs=4, rollout_steps=128, update_epochs=2, minibatches=4,
                            seed=3, env_threads=1, progress=False, backend=backend,
                            critic_warmup_updates=0, guard_every=0)
        _, _, histories[backend] = ppo.train(scenario, paper_actor(), cfg)
    n, t = histories["native"], histories["torch"]
    assert len(n) == len(t) == 2
    # The first update sees the same rollout (same random numbers, the same actions to rounding):
    # its statistics agree closely; later ones drift apart as chaotic flights may.
    for k in ("policy_loss", "value_loss", "approx_kl"):
        assert n[0][k] == pytest.approx(t[0][k], rel=1e-6, abs=1e-9), k
    assert n[0]["env_steps"] == t[0]["env_steps"] == 512


def test_evaluation_with_the_kernels_equals_pytorchs(tmp_path, monkeypatch):
    scenario = write_scenario(tmp_path, duration=8)
    actor = paper_actor()
    fast = evaluate.evaluate(actor, scenario, episodes=6, max_envs=3, threads=1)
    monkeypatch.setattr(native, "AVAILABLE", False)
    slow = evaluate.evaluate(actor, scenario, episodes=6, max_envs=3, threads=1)
    assert fast["hits"] == slow["hits"] and fast["terminations"] == slow["terminations"]
    assert fast["cep_m"] == pytest.approx(slow["cep_m"], abs=1e-9)
