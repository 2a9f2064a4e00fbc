"""What keeps the initial policy during fine-tuning (issue: fine-tuning that never loses what the
initialisation gave): the curve metrics against hand-made curves, the KL penalty to the initial
policy (zero there, positive away, its gradient against finite differences, the native update
against PyTorch's with it), the critic warm-up (the actor bit-identical), target-KL early
stopping, the learning-rate warm-up, and the experiment's selection rule."""
import copy
import math

import numpy as np
import pytest
import torch

from isim_rl import actor as actor_mod, curve_metrics as cm, experiment, native, ppo
from conftest import PAPER_POLICY, ppo_batch, write_scenario


def curve(*points):
    return [{"steps": s, "success": v} for s, v in points]


# --- curve metrics ----------------------------------------------------------------------------

DIP = curve((0, 0.70), (10, 0.96), (20, 0.40), (30, 0.97), (40, 0.99), (50, 0.98))
PLATEAU = curve((0, 0.70), (10, 0.70), (20, 0.70), (30, 0.70))
RISE = curve((0, 0.70), (10, 0.80), (20, 0.95), (30, 1.0))


def test_first_touch_counts_an_evaluation_it_falls_back_from():
    assert cm.first_touch(DIP, 0.95) == 10
    assert cm.stays_from(DIP, 0.95) == 30  # 10 touched, 20 fell to 0.40
    assert cm.stays_from(DIP, 0.70) == 30
    assert cm.first_touch(RISE, 0.95) == cm.stays_from(RISE, 0.95) == 20


def test_the_dip_is_the_worst_evaluation_after_the_start():
    assert cm.dip(DIP) == (0.40, 20)
    assert cm.dip(RISE) == (0.80, 10)
    assert cm.dip(curve((0, 0.7), (10, 0.5), (20, 0.5))) == (0.5, 10)  # the first of a tie
    assert cm.dip(curve((0, 0.7))) == (None, None)


def test_a_plateau_never_reaches_and_stays_at_its_level():
    assert cm.first_touch(PLATEAU, 0.95) is None and cm.stays_from(PLATEAU, 0.95) is None
    assert cm.stays_from(PLATEAU, 0.70) == 0
    assert cm.dip(PLATEAU) == (0.70, 10)
    assert cm.auc(PLATEAU) == pytest.approx(0.70)
    # a curve that ends below the level does not stay there, whatever it touched before
    assert cm.stays_from(curve((0, 0.2), (10, 0.99), (20, 0.9)), 0.95) is None


def test_the_area_is_the_trapezoid_mean_level():
    # (0.7 + 0.8)/2 + (0.8 + 0.95)/2 + (0.95 + 1)/2 over 3 intervals of 10
    assert cm.auc(RISE) == pytest.approx(((0.75 + 0.875 + 0.975) * 10) / 30)
    assert cm.auc(curve((0, 1.0), (7, 1.0), (20, 1.0))) == pytest.approx(1.0)
    assert cm.auc(curve((0, 0.0), (10, 1.0))) == pytest.approx(0.5)
    assert cm.auc(curve((0, 0.5))) is None
    with pytest.raises(ValueError):
        cm.auc(curve((0, 0.5), (0, 0.6)))


def test_the_selection_rule_excludes_an_arm_that_dips_below_the_floor():
    rows = []
    for arm, worst, stays, area in (("fast_but_dips", 0.5, 20, 0.9), ("slow", 0.7, 60, 0.8),
                                    ("steady", 0.7, 40, 0.85), ("steady_too", 0.68, 40, 0.86)):
        for seed in (1, 2):
            rows.append({"arm": arm, "worst_success": worst, "steps_stay_0_95": stays, "auc": area})
    assert experiment._best_arm(rows, ["fast_but_dips", "slow", "steady", "steady_too"], 0.638) == "steady_too"
    assert experiment._best_arm(rows, ["fast_but_dips"], 0.638) is None


# --- the KL penalty to the initial policy -------------------------------------------------------

def paper_actor(std=0.5):
    return actor_mod.from_policy_json(PAPER_POLICY, math.log(std))


def observations(n, seed):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-1, 1, n), rng.uniform(-0.6, 0.6, n), rng.uniform(0, 15, n),
                            rng.uniform(1, 50, n)])


def test_the_kl_is_zero_at_the_initial_policy_and_positive_away_from_it():
    rng = np.random.default_rng(1)
    mean0, log_std0 = rng.normal(size=(50, 2)), np.log([0.5, 0.3])
    for kl in (lambda *a: native.gaussian_kl(*a) if native.AVAILABLE else None,
               lambda *a: ppo.gaussian_kl(*(torch.from_numpy(np.asarray(x)) for x in a)).numpy()):
        zero = kl(mean0, log_std0, mean0, log_std0)
        if zero is None:
            continue
        np.testing.assert_allclose(zero, 0.0, atol=1e-15)
        assert np.all(kl(mean0 + 0.1, log_std0, mean0, log_std0) > 0)
        assert np.all(kl(mean0, log_std0 + 0.1, mean0, log_std0) > 0)
        # the closed form against a Monte-Carlo estimate of E_pi[log pi - log pi0]
        m, ls = mean0[:1] + [0.3, -0.2], log_std0 + [0.2, -0.1]
        x = m + np.exp(ls) * np.random.default_rng(2).normal(size=(400_000, 2))
        logp = lambda x, m, ls: (-(x - m) ** 2 / (2 * np.exp(2 * ls)) - ls - 0.5 * math.log(2 * math.pi)).sum(-1)
        assert kl(m, ls, mean0[:1], log_std0)[0] == pytest.approx(np.mean(logp(x, m, ls) - logp(x, mean0[:1], log_std0)),
                                                                   rel=0.02)


def batch(n, seed, actor):
    return ppo_batch(observations(n, seed), seed, actor)


@pytest.mark.skipif(not native.AVAILABLE, reason="isim_rl._native was not built")
def test_an_update_with_the_penalty_equals_pytorchs_and_pulls_toward_the_start():
    torch.manual_seed(4)
    init = paper_actor()
    moved = copy.deepcopy(init)
    with torch.no_grad():  # a policy away from the start: shifted output bias and std
        moved.net_x.body[-1].bias += 0.3
        moved.log_std += 0.2
    critic = ppo.Critic(4, (64, 64), *ppo.observation_scales(4))
    cfg = ppo.PPOConfig(update_epochs=2, minibatches=4)
    data = batch(512, 5, moved)
    perms = [torch.randperm(512) for _ in range(cfg.update_epochs)]
    mean0 = native.actor_mean(init, data[0])
    log_std0 = init.log_std.detach().numpy().copy()
    results = {}
    for coef in (0.0, 5.0):
        a1, c1 = copy.deepcopy(moved), copy.deepcopy(critic)
        opt = torch.optim.Adam([{"params": a1.parameters(), "lr": cfg.actor_lr},
                                {"params": c1.parameters(), "lr": cfg.critic_lr}], eps=1e-5)
        expected = ppo._torch_update(a1, c1, opt, cfg, *(torch.from_numpy(x) for x in data), perms, True,
                                     torch.from_numpy(mean0), torch.from_numpy(log_std0), coef)
        a2, c2 = copy.deepcopy(moved), copy.deepcopy(critic)
        learner = native.learner(a2, c2, cfg)
        got = learner.update(*data, torch.stack(perms).numpy(), cfg.minibatches, True, mean0, log_std0, coef)
        native.load_actor(a2, learner.actor())
        for k, v in expected.items():
            assert got[k] == pytest.approx(v, rel=1e-9, abs=1e-12), (coef, k)
        for p, q in zip(a1.parameters(), a2.parameters()):
            np.testing.assert_allclose(q.detach().numpy(), p.detach().numpy(), rtol=1e-9, atol=1e-12)
        kl_after = native.gaussian_kl(native.actor_mean(a2, data[0]), a2.log_std.detach().numpy(), mean0,
                                      log_std0).mean()
        results[coef] = (got["kl_init"], kl_after)
    assert results[5.0][0] > 0 and results[0.0][0] == 0.0  # reported only with the penalty on
    assert results[5.0][1] < results[0.0][1]  # the penalty pulled the actor back toward the start


def test_the_penalty_gradient_matches_finite_differences():
    torch.manual_seed(2)
    actor = paper_actor()
    obs = torch.from_numpy(observations(64, 3))
    with torch.no_grad():
        mean0 = actor(obs).clone() + 0.2
    log_std0 = actor.log_std.detach().clone() - 0.1
    loss = lambda: ppo.gaussian_kl(actor(obs), actor.log_std, mean0, log_std0).mean()
    value = loss()
    value.backward()
    grad = actor.log_std.grad.clone()
    h = 1e-6
    for i in range(2):
        with torch.no_grad():
            actor.log_std[i] += h
            up = loss().item()
            actor.log_std[i] -= 2 * h
            down = loss().item()
            actor.log_std[i] += h
        assert grad[i].item() == pytest.approx((up - down) / (2 * h), rel=1e-6)


# --- warm-ups and early stopping in training ----------------------------------------------------

def small(seed, **kw):
    cfg = dict(total_steps=1536, num_envs=4, rollout_steps=128, update_epochs=4, minibatches=4, seed=seed,
               env_threads=1, progress=False, critic_warmup_updates=0, kl_init_coef=0.0, target_kl=0.0,
               lr_warmup_steps=0, guard_every=0)
    cfg.update(kw)
    return ppo.PPOConfig(**cfg)


def train(scenario, cfg):
    actor = actor_mod.from_policy_json(PAPER_POLICY, math.log(cfg.init_std))
    _, _, history = ppo.train(scenario, actor, cfg)
    return actor, history


def test_the_critic_warmup_leaves_the_actor_bit_identical_then_trains_it(tmp_path):
    scenario = write_scenario(tmp_path, duration=6)
    cfg = small(3, critic_warmup_updates=2, kl_init_coef=1.0)
    start = actor_mod.from_policy_json(PAPER_POLICY, math.log(cfg.init_std)).state_dict()
    seen = []
    actor = actor_mod.from_policy_json(PAPER_POLICY, math.log(cfg.init_std))
    ppo.train(scenario, actor, cfg, on_update=lambda st: seen.append(
        (st["actor_lr"], all(torch.equal(actor.state_dict()[k], start[k]) for k in start))))
    assert seen[0] == (0.0, True) and seen[1] == (0.0, True)  # warm-up: the actor as it started, to the bit
    assert seen[2][0] == cfg.actor_lr and not seen[2][1]      # then its first update moves it


def test_target_kl_stops_the_epochs_and_is_the_plain_update_when_never_reached(tmp_path):
    scenario = write_scenario(tmp_path, duration=6)
    a_off, h_off = train(scenario, small(5))
    a_far, h_far = train(scenario, small(5, target_kl=1e9))  # epochs one call at a time, none stopped
    for p, q in zip(a_off.parameters(), a_far.parameters()):
        assert torch.equal(p, q)
    assert all(h["epochs"] == 4 for h in h_off + h_far)
    _, h_tiny = train(scenario, small(5, target_kl=1e-12))
    assert all(h["epochs"] == 1 for h in h_tiny)


def test_the_lr_warmup_rises_linearly_and_the_kl_weight_falls_linearly():
    cfg = ppo.PPOConfig(actor_lr=1e-4, lr_warmup_steps=4096, kl_init_coef=2.0, kl_init_anneal_steps=10_000)
    assert [ppo.actor_lr_at(cfg, s) for s in (1024, 2048, 4096, 8192)] == pytest.approx([2.5e-5, 5e-5, 1e-4, 1e-4])
    assert [ppo.kl_init_weight(cfg, s) for s in (0, 5000, 10_000, 20_000)] == pytest.approx([2.0, 1.0, 0.0, 0.0])
    assert ppo.kl_init_weight(ppo.PPOConfig(kl_init_coef=0.5, kl_init_anneal_steps=0), 10**6) == 0.5
    assert ppo.actor_lr_at(ppo.PPOConfig(lr_warmup_steps=0), 1) == ppo.PPOConfig().actor_lr


def test_bad_settings_are_refused():
    for kw in ({"kl_init_coef": -1}, {"kl_init_anneal_steps": -1}, {"lr_warmup_steps": -5}, {"target_kl": -0.1},
               {"target_kl": float("nan")}):
        with pytest.raises(ValueError):
            ppo.PPOConfig(**kw).validate()


# --- the guard ------------------------------------------------------------------------------------

def test_a_guard_that_accepts_everything_changes_nothing(tmp_path):
    scenario = write_scenario(tmp_path, duration=6)
    a_off, _ = train(scenario, small(7))
    a_on, h_on = train(scenario, small(7, guard_every=1, guard_episodes=4, guard_tolerance=1.0))
    for p, q in zip(a_off.parameters(), a_on.parameters()):
        assert torch.equal(p, q)  # the guard's episodes draw no training random numbers
    assert all(h["guard_accepted"] for h in h_on) and h_on[-1]["guard_rejections"] == 0
    assert h_on[-1]["guard_env_steps"] > 0


@pytest.mark.parametrize("backend", ["native", "torch"])
def test_a_rejected_update_puts_the_last_accepted_actor_back_to_the_bit(tmp_path, monkeypatch, backend):
    if backend == "native" and not native.AVAILABLE:
        pytest.skip("isim_rl._native was not built")
    scenario = write_scenario(tmp_path, duration=6)
    cfg = small(8, guard_every=1, guard_episodes=4, guard_tolerance=0.0, backend=backend)
    # A guard whose success falls at every check: every update is rolled back.
    calls = iter([1.0] + [0.0] * 100)
    monkeypatch.setattr(ppo._Guard, "_success", lambda self, actor: next(calls))
    start = actor_mod.from_policy_json(PAPER_POLICY, math.log(cfg.init_std)).state_dict()
    seen = []
    actor = actor_mod.from_policy_json(PAPER_POLICY, math.log(cfg.init_std))
    _, _, h = ppo.train(scenario, actor, cfg, on_update=lambda st: seen.append(
        all(torch.equal(actor.state_dict()[k], start[k]) for k in start)))
    assert all(seen) and len(seen) == 3  # after each rejected update the actor is the initial one
    assert [x["guard_accepted"] for x in h] == [False] * 3 and h[-1]["guard_rejections"] == 3
