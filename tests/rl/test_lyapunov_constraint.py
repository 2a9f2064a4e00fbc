"""Fine-tuning that keeps the certificate (isim_rl.lyapunov_constraint): the binding of the method's
axis problems against the case study's closed form (paper notes: D_x, D_y, W = p̄², eta = 2), the
shortfall through PyTorch against the C++ network evaluator, the Lagrangian's behaviour (the
multiplier rises while the constraint is violated and falls once it holds; the penalty steps
lower the constraint), counterexamples inside the RoI and outside the excluded set, the native
and PyTorch trainers agreeing with the constraint on, and the CLI's refusals."""
import subprocess
import sys

import numpy as np
import pytest
import torch

import interceptsim
from isim_rl import actor as actor_mod, lyapunov_constraint as lc, ppo
from conftest import PAPER_POLICY, write_scenario


def closed_form_d(axis, x, u):
    """Eq. derived_Lyapunov of the paper: D_x = p(-u/c + v p/c - (1 + p^2) w),
    D_y = p(-u/c + v p/c - p_x p w), written out here independently of the C++ model."""
    p, v, c, w = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
    if axis == "x":
        return p * (-u / c + v * p / c - (1 + p * p) * w)
    return p * (-u / c + v * p / c - x[:, 4] * p * w)


@pytest.fixture(scope="module")
def problems():
    f = interceptsim.PolicyFile(str(PAPER_POLICY))
    return {axis: interceptsim.LyapunovProblem(f, axis) for axis in ("x", "y")}


def roi_states(problem, n, seed=0):
    return np.random.default_rng(seed).uniform(problem.roi_lo, problem.roi_hi, size=(n, len(problem.state_names)))


@pytest.mark.parametrize("axis", ["x", "y"])
def test_terms_are_the_closed_form(problems, axis):
    p = problems[axis]
    assert p.eta == 2.0 and list(p.policy_inputs) == [0, 1, 2] and list(p.equilibrium_states) == [0]
    x = roi_states(p, 2000)
    u = np.random.default_rng(1).uniform(-150, 150, size=2000)
    a, b, w = p.terms(x)
    expect = closed_form_d(axis, x, u)
    assert np.max(np.abs(a + b * u - expect)) <= 1e-12 * np.max(np.abs(expect))
    assert np.max(np.abs(p.d(x, u[:, None]) - expect)) <= 1e-12 * np.max(np.abs(expect))
    np.testing.assert_allclose(w, x[:, 0] ** 2, rtol=1e-15)


def test_terms_refuse_bad_shapes(problems):
    with pytest.raises(interceptsim.InputError, match=r"shape \(N, 4\)"):
        problems["x"].terms(np.zeros((3, 5)))
    with pytest.raises(interceptsim.InputError, match="axis must be 'x' or 'y'"):
        interceptsim.LyapunovProblem(interceptsim.PolicyFile(str(PAPER_POLICY)), "z")


def config(**kw):
    return ppo.PPOConfig(lyapunov_constraint=True, constraint_states=4096, constraint_batch=1024,
                         constraint_counterexamples=128, **kw)


def test_shortfall_matches_the_cpp_network(problems):
    """The constraint's shortfall (PyTorch actor, binding's a, b, W) against the closed form with
    the network evaluated by the C++ policy-file evaluator."""
    actor = actor_mod.from_policy_json(PAPER_POLICY)
    c = lc.LyapunovConstraint(PAPER_POLICY, actor, config())
    f = interceptsim.PolicyFile(str(PAPER_POLICY))
    for axis, ax in c.axes.items():
        x = ax.fixed[0].numpy()
        assert np.all(np.abs(x[:, 0]) >= c.cfg.constraint_epsilon)  # outside the excluded set
        assert np.all(x >= ax.lo) and np.all(x <= ax.hi)
        rows = np.stack([x[:, 0], x[:, 0], x[:, 1], x[:, 2]], axis=1)  # (pbar_x, pbar_y, v_z, c_z)
        u = f.command(rows)[:, 0 if axis == "x" else 1]
        d = closed_form_d(axis, x, u)
        expect = np.maximum(0, d / x[:, 0] ** 2 + 2)
        with torch.no_grad():
            got = ax.shortfall(ax.fixed, *c.ranges).numpy()
        np.testing.assert_allclose(got, expect, rtol=1e-9, atol=1e-9)
        assert c.initial_violation[axis] == pytest.approx(np.mean(d >= 0), abs=1e-12)


def shifted_actor(shift):
    """The paper network with its output shifted by `shift` m/s (violates a large region)."""
    actor = actor_mod.from_policy_json(PAPER_POLICY)
    with torch.no_grad():
        for net in (actor.net_x, actor.net_y):
            net.output_offset += shift
    return actor


def test_multiplier_rises_while_violated_and_the_penalty_lowers_the_constraint():
    actor = actor_mod.from_policy_json(PAPER_POLICY)
    c = lc.LyapunovConstraint(PAPER_POLICY, actor, config(constraint_dual_lr=0.5))
    # Make the constraint violated after the budget was set: shift the output.
    with torch.no_grad():
        actor.net_x.linears()[-1].bias += 0.5
        actor.net_y.linears()[-1].bias += 0.5
    g = c.measure()
    assert all(g[a] > c.axes[a].budget for a in lc.AXES)
    terms = c.begin_update()
    stats = c.end_update()  # the dual ascent step
    for a in lc.AXES:
        expect = max(0.0, 1.0 + 0.5 * (g[a] / c.axes[a].budget - 1))
        assert stats[f"constraint_lambda_{a}"] == pytest.approx(expect, rel=1e-12)
        assert stats[f"constraint_lambda_{a}"] > 1.0
    # The Lagrangian's term: lambda (1 here) * (mean shortfall of its batch + of the
    # counterexamples) / budget, and descending it lowers the constraint on both axes.
    for a in lc.AXES:
        ax = c.axes[a]
        n = c.cfg.constraint_batch
        t = terms[a]
        states = np.zeros((n, len(ax.lo)))
        states[:, ax.inputs] = t["inputs"][:n]  # the network sees only these
        u = ax.command(torch.from_numpy(states), *c.ranges).detach().numpy()
        s = np.maximum(0, t["offset"][:n] + t["slope"][:n] * u)
        assert np.all(t["weight"][:n] == pytest.approx(1.0 / (ax.budget * n)))
        assert lc.penalty_loss(actor, {a: {k: v[:n] for k, v in t.items()}}).item() == pytest.approx(
            s.mean() / ax.budget, rel=1e-12)
    before = c.measure()
    opt = torch.optim.Adam(actor.parameters(), lr=1e-3)
    for _ in range(20):
        opt.zero_grad()
        lc.penalty_loss(actor, terms).backward()
        opt.step()
    after = c.measure()
    assert all(after[a] < before[a] for a in lc.AXES), (before, after)


def test_multiplier_falls_to_zero_once_the_constraint_holds():
    actor = actor_mod.from_policy_json(PAPER_POLICY)
    c = lc.LyapunovConstraint(PAPER_POLICY, actor, config(constraint_budget=10.0, constraint_dual_lr=0.5))
    lams = []
    for _ in range(3):
        assert c.begin_update() is not None or lams[-1] == 0.0
        lams.append(c.end_update()["constraint_lambda_x"])
    assert lams[0] < 1.0 and lams[-1] == 0.0  # g = budget / 10: -0.45 per update
    assert c.begin_update() is None  # lambda 0 on both axes: no term, PPO alone


def test_counterexamples_are_in_the_roi_and_short():
    actor = shifted_actor(-5.0)
    c = lc.LyapunovConstraint(PAPER_POLICY, actor, config())
    for axis, ax in c.axes.items():
        n = ax.refresh(c.ranges)
        assert n > 0
        x = ax.counter[0].numpy()
        assert len(x) == n <= c.cfg.constraint_counterexamples
        assert np.all(x >= ax.lo) and np.all(x <= ax.hi)
        assert np.all(np.abs(x[:, 0]) >= c.cfg.constraint_epsilon)
        with torch.no_grad():
            s = ax.shortfall(ax.counter, *c.ranges).numpy()
            pool = ax.shortfall(ax.fixed, *c.ranges).numpy()
        assert np.all(s > 0)
        # The ascent climbs: the counterexamples are worse than the typical state of the RoI.
        assert np.median(s) > np.quantile(pool, 0.9)


def test_native_and_torch_trainers_agree_with_the_constraint(tmp_path):
    scenario = write_scenario(tmp_path, duration=4)
    results = {}
    for backend in ("native", "torch"):
        cfg = ppo.PPOConfig(total_steps=512, num_envs=2, rollout_steps=128, update_epochs=2, minibatches=2,
                            backend=backend, guard_every=0, progress=False, env_threads=1,
                            lyapunov_constraint=True, constraint_states=2048, constraint_batch=512,
                            constraint_counterexamples=64, constraint_refresh_every=1,
                            constraint_budget=0.5)
        actor, _, history = ppo.train(scenario, actor_mod.from_policy_json(PAPER_POLICY), cfg)
        results[backend] = (actor, history)
    (a_n, h_n), (a_t, h_t) = results["native"], results["torch"]
    assert len(h_n) == 2 and h_n[-1]["constraint_lambda_x"] > 0
    for p, q in zip(a_n.parameters(), a_t.parameters()):
        np.testing.assert_allclose(p.detach().numpy(), q.detach().numpy(), rtol=1e-7, atol=1e-9)
    for k in ("constraint_g_x", "constraint_g_y", "constraint_lambda_x", "constraint_lambda_y"):
        assert h_n[-1][k] == pytest.approx(h_t[-1][k], rel=1e-7)


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "isim_rl", "train", *args], capture_output=True, text=True)


def test_cli_refuses_bad_constraint_options(tmp_path):
    scenario = write_scenario(tmp_path)
    base = ["--scenario", str(scenario), "--init", "lyapunov", "--steps", "1024", "--seed", "1", "--no-progress",
            "--lyapunov-constraint", "true"]
    r = run_cli(*base, "--out", str(tmp_path / "a"), "--constraint-budget", "-1")
    assert r.returncode == 2 and "constraint_budget must be a finite number >= 0" in r.stderr
    for eps in ("1.5", "0"):  # W = p̄² must stay > 0 on the constraint's states
        r = run_cli(*base, "--out", str(tmp_path / "b"), "--constraint-epsilon", eps)
        assert r.returncode == 2 and "constraint_epsilon must be in (0, 1)" in r.stderr, r.stderr
    missing = tmp_path / "missing.json"
    r = run_cli(*base, "--out", str(tmp_path / "c"), "--constraint-problem", str(missing))
    assert r.returncode == 2 and str(missing) in r.stderr, r.stderr
    assert not (tmp_path / "c").exists()
    r = run_cli(*base, "--out", str(tmp_path / "d"), "--constraint-problem", str(scenario))
    assert r.returncode == 2 and str(scenario) in r.stderr, r.stderr
