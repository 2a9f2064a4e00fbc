"""Gymnasium-style environments of InterceptSim's closed loop.

One step is one policy tick (the scenario's rates.command_hz, 30 Hz by default) of the full loop
(PX4-like cascade, the scenario's integrator, its oracle or rendered sensor, collision): the
agent's action replaces the scenario's policy at every tick at which the policy would act (from
policy.start_s, with a detection); the hover before the start and the hold-and-search while the
target is lost stay the runner's. The scenario's `rl:` section sets the observation, the action
and the reward (scenarios/include/isim/scenarios/rl_config.hpp has the definitions, the defaults
and the derivation of the observation's bounds).

Episodes: after reset(seed=S), episode e flies run e of the scenario's campaign with its seed
set to S (reset() without a seed goes on to the next episode), the run `interceptsim batch`
flies as its row e when S is the campaign's seed.

Actions: with rl.action.normalized false (the scenario files' default) the action space is the
physical one, v_x, v_y in [-max_lateral_mps, max_lateral_mps] m/s (and ω_y in
[-max_yaw_rate_degps, max_yaw_rate_degps] as rad/s for mode lateral_yaw); with true it is
[-1, 1] per component: an action is clipped to [-1, 1] and flies a * action_scale, action_scale
being that physical half-range per component (the C++ core maps, in one place; the loop always
gets the physical command). The constructors' action_normalized, when not None, replaces the
scenario's setting. policy_action(s)() are in the action space's terms (divided by action_scale
when normalised).

Observations (float64): p̄_x, p̄_y, v_z, c_z, then box width and height, detection age, body
rates p, q, r when the rl.observation flags are on. observation_space's bounds are finite where
the loop bounds the value (v_z in [0, policy.forward_speed_mps]; c_z: the fixed value for
distance source fixed, [0, f·2r/min_diameter_px] for box_size with the oracle, 0 meaning no
estimate; box size within the image; detection age in [0, duration_s]) and infinite where
nothing does (p̄, c_z of source true, body rates): rl_config.hpp says why.

Info (a dict): t_s, episode_index (the episode's index since the last seeded reset), run_index,
run_seed, cell, miss_distance_m (closest approach so far), and once the episode ended
termination, message and hit. The key "episode" is left to Gymnasium's RecordEpisodeStatistics
(which writes {"r", "l", "t"} there).

VectorInterceptEnv follows Gymnasium 1.x's vector API with same-step autoreset
(metadata["autoreset_mode"] is AutoresetMode.SAME_STEP): infos are a dict of arrays over the
environments, each key with a bool mask "_key" of the environments whose info has it (as
VectorEnv._add_info builds them; reset infos too). At a step that ends episodes, the ended
environments are reset within the step: their rows of the observation and of the regular info
keys are the next episode's first (its reset's), infos["final_obs"] is an object array with the
ended episodes' last observations (None elsewhere), infos["final_info"] a dict of arrays with
masks of their last infos (termination, message, hit, ...), and "_final_obs", "_final_info" the
mask of the environments that ended; none of the four is there when no episode ended.
"""
import os

import numpy as np

from . import _core
from .gym_compat import AutoresetMode, EnvBase, VectorEnvBase
from .spaces import Box, HAVE_GYMNASIUM, _gym


def _check_options(options):
    if options:
        raise ValueError(f"reset(): no options are supported, got {sorted(options)}")


def _check_seed(seed):
    if seed is None:
        return None
    seed = int(seed)
    if seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed}")
    return seed


def _normalized(value):
    return None if value is None else bool(value)


class InterceptEnv(EnvBase):
    """One interception environment on a scenario file (a policy scenario with a target).

    observation_space, action_space: float64 Boxes (see the module's doc and the rl: section);
    action_scale: the physical half-range of each action component (action_normalized: whether
    the action space is [-1, 1], then an action a flies a * action_scale).
    render() returns the onboard camera's last frame as an RGB uint8 array (height, width, 3)
    when the scenario's sensor renders (sensor.source: render), else None.
    policy_action() is the action the scenario's own policy would take at this tick.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario, render_mode=None, action_normalized=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', not {render_mode!r}")
        self._core = None
        self.scenario_path = os.fspath(scenario)
        self._core = _core.EnvCore(self.scenario_path, _normalized(action_normalized))
        self.render_mode = render_mode
        self.observation_space = Box(self._core.observation_low, self._core.observation_high, dtype=np.float64)
        self.action_space = Box(self._core.action_low, self._core.action_high, dtype=np.float64)
        self.action_mode = self._core.action_mode
        self.action_normalized = self._core.action_normalized
        self.action_scale = self._core.action_scale

    def reset(self, *, seed=None, options=None):
        _check_options(options)
        seed = _check_seed(seed)
        self._require_open()
        super().reset(seed=seed)  # np_random (unused by the loop) seeded as Gymnasium's Env does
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
        """Releases the environment; closing again does nothing (as Gymnasium's Env.close)."""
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


class VectorInterceptEnv(VectorEnvBase):
    """num_envs InterceptEnvs stepped together in C++ worker threads with the GIL released: a
    gymnasium.vector.VectorEnv with same-step autoreset (see the module's doc for the infos).

    Environment i equals InterceptEnv(scenario) reset with seed + i (when seeded) and given the
    same actions, whatever the thread count. num_envs, single_observation_space,
    single_action_space, observation_space and action_space (batched: num_envs rows),
    metadata["autoreset_mode"], render_mode (None), spec (None), closed, np_random,
    np_random_seed and unwrapped are Gymnasium's; action_scale and action_normalized as in
    InterceptEnv; policy_actions() the scenario policy's action in every environment.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, scenario, num_envs, threads=None, action_normalized=None):
        self._core = None
        num_envs = int(num_envs)
        threads = _default_threads(num_envs) if threads is None else int(threads)
        self.scenario_path = os.fspath(scenario)
        normalized = _normalized(action_normalized)
        self._core = _core.VectorCore(self.scenario_path, num_envs, threads, normalized)
        probe = _core.EnvCore(self.scenario_path, normalized)
        self.num_envs = num_envs
        self.threads = self._core.threads
        self.metadata = dict(type(self).metadata)
        self.render_mode = None
        self.action_mode = probe.action_mode
        self.action_normalized = probe.action_normalized
        self.action_scale = probe.action_scale
        self.single_observation_space = Box(probe.observation_low, probe.observation_high, dtype=np.float64)
        self.single_action_space = Box(probe.action_low, probe.action_high, dtype=np.float64)
        n = num_envs
        self.observation_space = Box(np.tile(probe.observation_low, (n, 1)), np.tile(probe.observation_high, (n, 1)),
                                     dtype=np.float64)
        self.action_space = Box(np.tile(probe.action_low, (n, 1)), np.tile(probe.action_high, (n, 1)),
                                dtype=np.float64)

    def reset(self, *, seed=None, options=None):
        """Resets every environment (environment i with seed + i when seeded): (observations,
        infos), infos a dict of arrays with "_key" masks."""
        _check_options(options)
        seed = _check_seed(seed)
        self._require_open()
        super().reset(seed=seed)  # np_random as Gymnasium's VectorEnv.reset seeds it
        return self._core.reset(seed)

    def step(self, actions):
        self._require_open()
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {a.shape}")
        return self._core.step(a)

    def policy_actions(self):
        """The scenario policy's action in every environment (rows), in the action space's terms,
        e.g. to fly the paper's network through the vector environment (zeros for an episode that
        ended at its reset); computed on the environments' worker threads from 32 environments on
        (below, waking them costs more than the work)."""
        self._require_open()
        return self._core.policy_actions()

    def close_extras(self, **kwargs):
        self._core = None

    def _require_open(self):
        if self._core is None:
            raise RuntimeError("the environment is closed")


if HAVE_GYMNASIUM:  # pragma: no cover - only where gymnasium is installed
    try:
        _gym.register(id="InterceptSim/Intercept-v0", entry_point="interceptsim.env:InterceptEnv")
    except Exception:  # already registered (module reloaded)
        pass
