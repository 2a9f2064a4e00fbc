"""The observation space's bounds (finite where the loop bounds a value; rl_config.hpp derives
them) hold over whole episodes of the shipped scenarios, and the normalised action space
(rl.action.normalized) maps [-1, 1] linearly to the physical limits."""
import math
import pathlib

import numpy as np
import pytest
import yaml

import interceptsim as isim
from conftest import PAPER, SOURCE, paper_scenario

ALL_OBS = {"box_size": True, "detection_age": True, "body_rates": True}


def variant(work, shipped, distance=None, observation=ALL_OBS, action=None):
    """The shipped scenario resolved (every default written out), with its campaign, the rl
    observation flags and optionally another policy.distance or rl.action, as a file in `work`."""
    path = SOURCE / "scenarios" / shipped
    doc = yaml.safe_load(isim.resolve(path)[0])
    raw = yaml.safe_load(path.read_text())
    if "campaign" in raw:
        doc["campaign"] = raw["campaign"]
    doc["rl"]["observation"] = dict(observation)
    if distance:
        doc["policy"]["distance"].update(distance)
    if action:
        doc["rl"]["action"].update(action)
    name = f"{path.stem}_{(distance or {}).get('source', 'shipped')}.yaml"
    out = pathlib.Path(work) / name
    out.write_text(yaml.safe_dump(doc, sort_keys=False))
    return out


def episodes(env, count, seed, random_actions=False):
    """Every observation of `count` episodes (the reset's, each step's, the last one)."""
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    seen = [obs]
    for _ in range(count):
        while True:
            if random_actions:
                a = rng.uniform(env.action_space.low, env.action_space.high)
            else:
                try:
                    a = env.policy_action()
                except RuntimeError:  # paper_nn refuses c_z <= 0 (source true: the target is behind)
                    a = np.zeros(env.action_space.shape)
            obs, _, term, trunc, info = env.step(a)
            seen.append(obs)
            if term or trunc:
                break
        obs, _ = env.reset()
        seen.append(obs)
    return np.array(seen)


def test_declared_bounds():
    env = isim.InterceptEnv(PAPER)
    o = env.observation_space
    # p̄ unbounded (no sound bound: rl_config.hpp), v_z in [0, forward speed], c_z fixed at 10 m.
    assert np.all(np.isinf(o.low[:2])) and np.all(np.isinf(o.high[:2]))
    assert (o.low[2], o.high[2]) == (0, 15) and (o.low[3], o.high[3]) == (10, 10)


@pytest.mark.parametrize("source", ["fixed", "true", "box_size"])
def test_bounds_per_distance_source_and_extra(work, source):
    env = isim.InterceptEnv(variant(work, "paper_balloon_15ms.yaml", distance={"source": source}))
    lo, hi = env.observation_space.low, env.observation_space.high
    assert env.observation_space.shape == (10,)
    cz = {"fixed": (10, 10), "true": (-math.inf, math.inf),
          # box_size, oracle: c_z = f·2r/max(w, h) with max(w, h) >= min_diameter_px (2 px)
          "box_size": (0, 640 * 2 * 0.15 / 2.0 * (1 + 1e-9))}[source]
    assert (lo[3], hi[3]) == pytest.approx(cz, rel=1e-15)
    np.testing.assert_array_equal(lo[4:7], [0, 0, 0])
    np.testing.assert_array_equal(hi[4:7], [1280, 720, 12])  # image size, duration_s
    assert np.all(np.isinf(lo[7:])) and np.all(np.isinf(hi[7:]))  # body rates: no sound bound


SHIPPED = ["paper_balloon_15ms.yaml", "moving_target.yaml", "wind_gusts.yaml", "offset_sweep.yaml",
           "latency_sweep.yaml"]


@pytest.mark.parametrize("shipped", SHIPPED)
@pytest.mark.parametrize("source", ["fixed", "true", "box_size"])
def test_observations_of_whole_episodes_stay_inside_the_bounds(work, shipped, source):
    env = isim.InterceptEnv(variant(work, shipped, distance={"source": source}))
    space = env.observation_space
    for random_actions in (False, True):  # random actions lose the target: last observations without it
        seen = episodes(env, 4, seed=21, random_actions=random_actions)
        assert np.all(np.isfinite(seen)), "an observation is NaN or infinite"
        bad = [(k, o) for k, o in enumerate(seen) if o not in space]
        assert not bad, f"outside {space.low} .. {space.high}: {bad[:3]}"


def test_where_the_bounds_are_infinite_the_obvious_finite_ones_fail(work):
    # Why p̄ and the body rates keep ±inf (rl_config.hpp): the agent's own actions take p̄ past
    # the level-flight half-width / f (1.0) and the roll rate past MC_ROLLRATE_MAX (220 deg/s, a
    # bound on the rate setpoint only); c_z of source true goes negative (the target behind).
    env = isim.InterceptEnv(variant(work, "paper_balloon_15ms.yaml", distance={"source": "true"}))
    seen = np.concatenate([episodes(env, 10, seed=21, random_actions=r) for r in (False, True)])
    assert np.abs(seen[:, 0]).max() > 1.0
    assert np.degrees(np.abs(seen[:, 7]).max()) > 220
    assert seen[:, 3].min() < 0
    # box_size without a detection: 0 (no estimate), not NaN
    env = isim.InterceptEnv(variant(work, "paper_balloon_15ms.yaml", distance={"source": "box_size"}))
    seen = episodes(env, 10, seed=21, random_actions=True)
    assert np.all(np.isfinite(seen)) and np.any(seen[:, 3] == 0)


def test_rendered_observations_stay_inside_the_bounds(work):
    env = isim.InterceptEnv(variant(work, "paper_balloon_15ms_hsv.yaml", distance={"source": "box_size"}))
    seen = episodes(env, 1, seed=3)
    assert np.all(np.isfinite(seen)) and all(o in env.observation_space for o in seen)
    assert np.isinf(env.observation_space.high[3])  # a rendered image's detector has no minimum box


# --- the normalised action space -----------------------------------------------------------------

def test_the_resolved_scenario_has_the_new_key_and_it_defaults_to_physical():
    doc = yaml.safe_load(isim.resolve(PAPER)[0])
    assert doc["rl"]["action"]["normalized"] is False
    env = isim.InterceptEnv(PAPER)
    assert not env.action_normalized
    np.testing.assert_array_equal(env.action_space.high, [10, 10])
    np.testing.assert_array_equal(env.action_scale, [10, 10])


def test_normalised_actions_map_linearly_to_the_physical_limits(work):
    p = paper_scenario(work, extra="rl:\n  action: {normalized: true, mode: lateral_yaw, max_lateral_mps: 6, "
                                   "max_yaw_rate_degps: 90}\n")
    phys = isim.InterceptEnv(paper_scenario(work, name="phys", extra="rl:\n  action: {mode: lateral_yaw, "
                                            "max_lateral_mps: 6, max_yaw_rate_degps: 90}\n"))
    norm = isim.InterceptEnv(p)
    assert norm.action_normalized and not phys.action_normalized
    np.testing.assert_array_equal(norm.action_space.low, [-1, -1, -1])
    np.testing.assert_array_equal(norm.action_space.high, [1, 1, 1])
    np.testing.assert_array_equal(norm.action_scale, [6, 6, np.pi / 2])
    np.testing.assert_array_equal(phys.action_scale, phys.action_space.high)
    # Clipped to [-1, 1], then times the half-range: the physical env given clip(u)·scale flies
    # the same episode to the bit (the same product in IEEE arithmetic).
    rng = np.random.default_rng(4)
    a, b = norm.reset(seed=2)[0], phys.reset(seed=2)[0]
    np.testing.assert_array_equal(a, b)
    for _ in range(400):
        u = rng.uniform(-1.5, 1.5, size=3)
        u[:2] += 0.5 * norm.policy_action()[:2]
        oa, ra, ta, tra, ia = norm.step(u)
        ob, rb, tb, trb, ib = phys.step(np.clip(u, -1, 1) * norm.action_scale)
        np.testing.assert_array_equal(oa, ob)
        assert (ra, ta, tra) == (rb, tb, trb)
        if ta or tra:
            assert ia == ib
            break
    # policy_action() is in the action space's terms: the physical one divided by the scale.
    norm.reset(seed=5), phys.reset(seed=5)
    np.testing.assert_array_equal(norm.policy_action(), phys.policy_action() / norm.action_scale)


def test_the_constructors_override_the_scenarios_setting(work):
    env = isim.InterceptEnv(PAPER, action_normalized=True)
    assert env.action_normalized and np.array_equal(env.action_space.high, [1, 1])
    np.testing.assert_array_equal(env.action_scale, [10, 10])
    env.reset(seed=1)
    assert yaml.safe_load(env.episode_scenario_yaml())["rl"]["action"]["normalized"] is True
    venv = isim.VectorInterceptEnv(PAPER, num_envs=2, threads=1, action_normalized=True)
    assert venv.action_normalized and np.array_equal(venv.single_action_space.high, [1, 1])
    np.testing.assert_array_equal(venv.action_space.low, -np.ones((2, 2)))
    np.testing.assert_array_equal(venv.action_scale, [10, 10])
    p = paper_scenario(work, extra="rl:\n  action: {normalized: true}\n")
    back = isim.VectorInterceptEnv(p, num_envs=2, threads=1, action_normalized=False)
    assert not back.action_normalized and np.array_equal(back.single_action_space.high, [10, 10])
    assert isim.VectorInterceptEnv(p, num_envs=1).action_normalized  # None: the scenario's
    # A normalised vector env given u flies as the physical one given u * scale.
    phys = isim.VectorInterceptEnv(PAPER, num_envs=2, threads=1)
    a, b = venv.reset(seed=9)[0], phys.reset(seed=9)[0]
    np.testing.assert_array_equal(a, b)
    for _ in range(150):
        u = venv.policy_actions()
        np.testing.assert_array_equal(u, phys.policy_actions() / venv.action_scale)
        oa, *_ = venv.step(u)
        ob, *_ = phys.step(np.clip(u, -1, 1) * venv.action_scale)
        np.testing.assert_array_equal(oa, ob)


# --- policy_actions on the worker pool -------------------------------------------------------------

@pytest.mark.parametrize("n", [5, 33])  # below and above VectorCore::kPoolMinEnvs (32): serial and pooled
def test_policy_actions_on_the_pool_equal_the_serial_ones(n):
    venvs = [isim.VectorInterceptEnv(PAPER, num_envs=n, threads=t) for t in (1, 3)]
    singles = [isim.InterceptEnv(PAPER) for _ in range(n)]
    for v in venvs:
        v.reset(seed=30)
    for i, e in enumerate(singles):
        e.reset(seed=30 + i)
    for k in range(260):  # through the autoresets
        serial = np.array([e.policy_action() for e in singles])  # one env after the other
        for v in venvs:
            np.testing.assert_array_equal(v.policy_actions(), serial)
        a = serial + 0.2 * np.sin(0.1 * k + np.arange(n))[:, None]
        for v in venvs:
            v.step(a)
        for i, e in enumerate(singles):
            _, _, term, trunc, _ = e.step(a[i])
            if term or trunc:
                e.reset()
