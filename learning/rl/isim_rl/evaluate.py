"""Deterministic evaluation of an actor on a fixed, held-out campaign.

The actor's mean action (no sampling; computed by the native kernels where built, isim_rl.native),
clipped to the action space, flies `episodes` episodes of
the scenario's VectorInterceptEnv reset with `seed` (EVAL_SEED by default, never a training
reset seed: training uses seed * ppo.SEED_STRIDE + i < EVAL_SEED for training seeds below 10^8).
With E = min(episodes, max_envs) environments, environment i flies its first
episodes // E (+1 for i < episodes % E) episodes; environment i's episode stream is fixed by
seed + i, so the same (scenario, episodes, seed, max_envs) is the same set of episodes for every
actor. Returns the success rate (hits / episodes) with its 95 % Wilson score interval
(scipy.stats.binomtest), the CEP taken as the median closest approach (info miss_distance_m; the
campaign summary's CEP is the median radial miss in the target plane, a different quantity),
the mean miss, the mean return and the count of each termination.
"""
import collections

import numpy as np
from scipy.stats import binomtest

import interceptsim

from . import native

EVAL_SEED = 10**12  # environment i of the evaluation campaign: reset seed EVAL_SEED + i
GUARD_SEED = 2 * 10**12  # the trainer's guard campaign (ppo.PPOConfig.guard_every): other episodes


def wilson_interval(hits, n):
    """95 % Wilson score interval of hits / n ((0, 1) when n = 0)."""
    if n == 0:
        return 0.0, 1.0
    ci = binomtest(int(hits), int(n)).proportion_ci(confidence_level=0.95, method="wilson")
    return float(ci.low), float(ci.high)


class Evaluator:
    """Keeps the evaluation environments of one campaign for repeated evaluations."""

    def __init__(self, scenario, episodes=100, seed=EVAL_SEED, max_envs=16, threads=None):
        if episodes < 1 or max_envs < 1:
            raise ValueError("episodes and max_envs must be >= 1")
        self.episodes, self.seed = int(episodes), int(seed)
        n = min(self.episodes, int(max_envs))
        self.env = interceptsim.VectorInterceptEnv(scenario, n, threads=threads)
        self.quota = np.full(n, self.episodes // n)
        self.quota[: self.episodes % n] += 1

    def __call__(self, actor):
        env, n = self.env, self.env.num_envs
        low, high = env.single_action_space.low, env.single_action_space.high
        obs, _ = env.reset(seed=self.seed)
        done_count = np.zeros(n, dtype=int)
        ep_return = np.zeros(n)
        returns, hits, misses, terminations = [], [], [], collections.Counter()
        mean = native.mean_function(actor)
        steps = 0
        while np.any(done_count < self.quota):
            action = np.clip(mean(obs), low, high)
            obs, reward, terminated, truncated, infos = env.step(action)
            steps += n
            ep_return += reward
            if "_final_info" in infos:
                for i in np.nonzero(infos["_final_info"])[0]:
                    if done_count[i] < self.quota[i]:
                        info = {k: v[i] for k, v in infos["final_info"].items() if not k.startswith("_")}
                        returns.append(ep_return[i])
                        hits.append(bool(info.get("hit", False)))
                        misses.append(info["miss_distance_m"])
                        terminations[info.get("termination", "")] += 1
                        done_count[i] += 1
                    ep_return[i] = 0.0
        k, total = int(np.sum(hits)), len(hits)
        lo, hi = wilson_interval(k, total)
        return {"episodes": total, "hits": k, "success_rate": k / total, "ci95_lo": lo, "ci95_hi": hi,
                "cep_m": float(np.median(misses)), "miss_mean_m": float(np.mean(misses)),
                "return_mean": float(np.mean(returns)), "terminations": dict(terminations), "env_steps": steps}

    def close(self):
        self.env.close()


def evaluate(actor, scenario, episodes=100, seed=EVAL_SEED, max_envs=16, threads=None):
    """One evaluation (see the module's doc); a dict with episodes, hits, success_rate,
    ci95_lo, ci95_hi, cep_m, miss_mean_m, return_mean, terminations, env_steps (the steps the
    vector environment took, all its environments together)."""
    ev = Evaluator(scenario, episodes, seed, max_envs, threads)
    try:
        return ev(actor)
    finally:
        ev.close()
