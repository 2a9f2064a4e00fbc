"""Gymnasium-style environments of InterceptSim's closed loop.

One step is one policy tick (the scenario's rates.command_hz, 30 Hz by default) of the full loop
(PX4-like cascade, the scenario's integrator, its oracle or rendered sensor, collision): the
agent's action replaces the scenario's policy at every tick at which the policy would act (from
policy.start_s, with a detection); the hover before the start and the hold-and-search while the
target is lost stay the runner's. The scenario's `rl:` section sets the observation, the action
and the reward (scenarios/include/isim/scenarios/rl_config.hpp has the definitions and defaults).

Episodes: after reset(seed=S), episode e flies run e of the scenario's campaign with its seed
set to S (reset() without a seed goes on to the next episode), the run `interceptsim batch`
flies as its row e when S is the campaign's seed.
"""
import os

import numpy as np

from . import _core
from .spaces import Box, HAVE_GYMNASIUM, _gym

_EnvBase = _gym.Env if HAVE_GYMNASIUM else object


def _check_options(options):
    if options:
        raise ValueError(f"reset(): no options are supported, got {sorted(options)}")


class InterceptEnv(_EnvBase):
    """One interception environment on a scenario file (a policy scenario with a target).

    observation_space, action_space: float64 Boxes (see the module's doc and the rl: section).
    render() returns the onboard camera's last frame as an RGB uint8 array (height, width, 3)
    when the scenario's sensor renders (sensor.source: render), else None.
    policy_action() is the action the scenario's own policy would take at this tick.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario, render_mode=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self.scenario_path = os.fspath(scenario)
        self._core = _core.EnvCore(self.scenario_path)
        self.render_mode = render_mode
        self.observation_space = Box(self._core.observation_low, self._core.observation_high, dtype=np.float64)
        self.action_space = Box(self._core.action_low, self._core.action_high, dtype=np.float64)
        self.action_mode = self._core.action_mode
        self._np_random = None

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value

    def reset(self, *, seed=None, options=None):
        _check_options(options)
        if seed is not None:
            seed = int(seed)
            if seed < 0:
                raise ValueError(f"seed must be a non-negative integer, got {seed}")
            self._np_random = np.random.default_rng(seed)
        self._require_open()
        obs, info = self._core.reset(seed)
        return obs, info

    def step(self, action):
        self._require_open()
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action must have shape {self.action_space.shape}, got {a.shape}")
        obs, reward, terminated, truncated, info = self._core.step(a)
        return obs, float(reward), bool(terminated), bool(truncated), info

    def policy_action(self):
        self._require_open()
        return self._core.policy_action()

    def episode_scenario_yaml(self):
        """The resolved scenario of the current episode (its sampled values set); with
        info['run_seed'] it is what `interceptsim fly FILE --seed SEED` flies identically."""
        self._require_open()
        return self._core.episode_scenario_yaml()

    def render(self):
        self._require_open()
        if self.render_mode != "rgb_array":
            return None
        return self._core.frame()

    def close(self):
        self._core = None

    def _require_open(self):
        if self._core is None:
            raise RuntimeError("the environment is closed")


def _default_threads(num_envs):
    try:
        cpus = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        cpus = os.cpu_count() or 1
    return max(1, min(num_envs, cpus))


class VectorInterceptEnv:
    """num_envs InterceptEnvs stepped together in C++ worker threads with the GIL released.

    Environment i equals InterceptEnv(scenario) reset with seed + i (when seeded) and given the
    same actions, whatever the thread count. An environment whose episode ends is reset at once
    (the next episode of its stream): that step returns the new episode's first observation, and
    infos["final_observation"][i], infos["final_info"][i] (masks "_final_observation",
    "_final_info") hold the end, as Gymnasium 0.29's vector environments do.
    """

    metadata = {"autoreset_mode": "same-step"}

    def __init__(self, scenario, num_envs, threads=None):
        num_envs = int(num_envs)
        threads = _default_threads(num_envs) if threads is None else int(threads)
        self.scenario_path = os.fspath(scenario)
        self._core = _core.VectorCore(self.scenario_path, num_envs, threads)
        probe = _core.EnvCore(self.scenario_path)
        self.num_envs = num_envs
        self.threads = self._core.threads
        self.single_observation_space = Box(probe.observation_low, probe.observation_high, dtype=np.float64)
        self.single_action_space = Box(probe.action_low, probe.action_high, dtype=np.float64)
        n = num_envs
        self.observation_space = Box(np.tile(probe.observation_low, (n, 1)), np.tile(probe.observation_high, (n, 1)),
                                     dtype=np.float64)
        self.action_space = Box(np.tile(probe.action_low, (n, 1)), np.tile(probe.action_high, (n, 1)),
                                dtype=np.float64)

    def reset(self, *, seed=None, options=None):
        _check_options(options)
        if seed is not None and int(seed) < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed}")
        self._require_open()
        obs, infos = self._core.reset(None if seed is None else int(seed))
        keys = ("episode", "run_index", "run_seed", "t_s")
        return obs, {k: np.array([i[k] for i in infos]) for k in keys}

    def step(self, actions):
        self._require_open()
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {a.shape}")
        obs, rewards, terminated, truncated, final_obs, t, miss, ended = self._core.step(a)
        infos = {"t_s": t, "miss_distance_m": miss}
        if ended:
            n = self.num_envs
            final_observation = np.full(n, None, dtype=object)
            final_info = np.full(n, None, dtype=object)
            mask = np.zeros(n, dtype=bool)
            for i, info in ended:
                final_observation[i] = final_obs[i].copy()
                final_info[i] = info
                mask[i] = True
            infos.update(final_observation=final_observation, _final_observation=mask,
                         final_info=final_info, _final_info=mask.copy())
        return obs, rewards, terminated, truncated, infos

    def policy_actions(self):
        """The scenario policy's action in every environment (rows), e.g. to fly the paper's
        network through the vector environment (zeros for an episode that ended at its reset)."""
        self._require_open()
        return self._core.policy_actions()

    def close(self):
        self._core = None

    def _require_open(self):
        if self._core is None:
            raise RuntimeError("the environment is closed")


if HAVE_GYMNASIUM:  # pragma: no cover - only where gymnasium is installed
    try:
        _gym.register(id="InterceptSim/Intercept-v0", entry_point="interceptsim.env:InterceptEnv")
    except Exception:  # already registered (module reloaded)
        pass
