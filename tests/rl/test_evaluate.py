"""Deterministic evaluation on a held-out campaign."""
import math

import numpy as np

import interceptsim as isim
from isim_rl import actor as A
from isim_rl import evaluate as E

from conftest import PAPER_POLICY


def wilson(k, n, z=1.959963984540054):
    p = k / n
    den = 1 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, c - h), min(1.0, c + h)


def test_wilson_interval():
    for k, n in ((0, 10), (3, 10), (64, 64), (95, 100), (1, 1)):
        np.testing.assert_allclose(E.wilson_interval(k, n), wilson(k, n), rtol=0, atol=1e-12)
    assert E.wilson_interval(0, 0) == (0.0, 1.0)


def test_evaluation_is_the_paper_policy_flown_by_the_env(scenario):
    actor = A.from_policy_json(PAPER_POLICY)
    res = E.evaluate(actor, scenario, episodes=10, seed=77, max_envs=4, threads=1)
    # the same campaign flown with the scenario's own policy: 4 envs, quotas 3, 3, 2, 2
    env = isim.VectorInterceptEnv(scenario, 4, threads=1)
    obs, _ = env.reset(seed=77)
    quota, count, misses, hits = [3, 3, 2, 2], [0] * 4, [], 0
    while any(c < q for c, q in zip(count, quota)):
        obs, r, term, trunc, infos = env.step(env.policy_actions())
        for i in np.nonzero(infos.get("_final_info", np.zeros(4, bool)))[0]:
            if count[i] < quota[i]:
                misses.append(infos["final_info"]["miss_distance_m"][i])
                hits += infos["final_info"]["hit"][i]
                count[i] += 1
    assert res["episodes"] == 10 and res["hits"] == hits and res["success_rate"] == hits / 10
    assert math.isclose(res["cep_m"], float(np.median(misses)), rel_tol=1e-6)
    assert (res["ci95_lo"], res["ci95_hi"]) == E.wilson_interval(hits, 10)
    assert sum(res["terminations"].values()) == 10
    assert math.isfinite(res["return_mean"])
    again = E.evaluate(actor, scenario, episodes=10, seed=77, max_envs=4, threads=2)
    assert again == res
    other = E.evaluate(actor, scenario, episodes=10, seed=78, max_envs=4, threads=1)
    assert other["cep_m"] != res["cep_m"]
