"""VectorInterceptEnv: N environments stepped in C++ threads equal N single environments (reset
with seed + i, given the same actions), whatever the thread count, auto-reset included."""
import numpy as np
import pytest

import interceptsim as isim
from conftest import PAPER


def _roll_vector(n, threads, steps, seed):
    venv = isim.VectorInterceptEnv(PAPER, num_envs=n, threads=threads)
    obs, infos = venv.reset(seed=seed)
    log = [obs.copy()]
    ends = []
    for k in range(steps):
        a = venv.policy_actions()
        a[:, 0] += 0.3 * np.sin(0.1 * k + np.arange(n))  # not only the policy: actions differ per env
        obs, r, term, trunc, infos = venv.step(a)
        log.append(np.column_stack([obs, r, term, trunc]))
        if "final_info" in infos:
            for i in np.flatnonzero(infos["_final_info"]):
                ends.append((k, i, infos["final_info"]["termination"][i], infos["final_info"]["miss_distance_m"][i],
                             tuple(infos["final_obs"][i])))
    return log, ends


def _roll_singles(n, steps, seed):
    envs = [isim.InterceptEnv(PAPER) for _ in range(n)]
    obs = np.array([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    log = [obs.copy()]
    ends = []
    for k in range(steps):
        rows = []
        for i, e in enumerate(envs):
            a = e.policy_action()
            a[0] += 0.3 * np.sin(0.1 * k + i)
            o, r, term, trunc, info = e.step(a)
            if term or trunc:
                ends.append((k, i, info["termination"], info["miss_distance_m"], tuple(o)))
                o, _ = e.reset()
            rows.append(np.concatenate([o, [r, term, trunc]]))
        log.append(np.array(rows))
    return log, ends


def test_vector_env_equals_single_envs_on_any_thread_count():
    n, steps = 3, 200  # an episode is ~100-140 ticks: every env auto-resets at least once
    singles, single_ends = _roll_singles(n, steps, seed=11)
    for threads in (1, 2, 3):
        vec, vec_ends = _roll_vector(n, threads, steps, seed=11)
        for a, b in zip(vec, singles):
            np.testing.assert_array_equal(a, b)
        assert vec_ends == single_ends
    assert len({i for _, i, *_ in single_ends}) == n


def test_batched_spaces_and_infos():
    venv = isim.VectorInterceptEnv(PAPER, num_envs=4, threads=2)
    assert venv.observation_space.shape == (4, 4) and venv.action_space.shape == (4, 2)
    assert venv.single_observation_space.shape == (4,)
    obs, infos = venv.reset(seed=0)
    assert obs.shape == (4, 4) and obs.dtype == np.float64
    np.testing.assert_array_equal(infos["episode_index"], [0, 0, 0, 0])
    obs, r, term, trunc, infos = venv.step(np.zeros((4, 2)))
    assert r.shape == (4,) and term.dtype == bool and trunc.dtype == bool
    assert infos["t_s"].shape == (4,)
    with pytest.raises(ValueError):
        venv.step(np.zeros((3, 2)))
    bad = np.zeros((4, 2))
    bad[2, 1] = np.nan
    before = venv.policy_actions()
    with pytest.raises(ValueError, match="finite"):
        venv.step(bad)
    np.testing.assert_array_equal(venv.policy_actions(), before)  # nothing moved
