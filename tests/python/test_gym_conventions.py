"""Gymnasium 1.x's conventions, stated as assertions (Gymnasium is not installed here, so its rules
are written out, each with the source file or page it comes from; no Gymnasium code is copied):

- the info key "episode" belongs to RecordEpisodeStatistics (gymnasium/wrappers/common.py and
  gymnasium/wrappers/vector/common.py): it asserts the key is free at an episode's end and
  writes {"r", "l", "t"} there;
- a vector environment's attributes (gymnasium/vector/vector_env.py, VectorEnv), with
  metadata["autoreset_mode"] an AutoresetMode (gymnasium.farama.org "Autoreset Mode";
  RecordEpisodeStatistics asserts isinstance(metadata["autoreset_mode"], AutoresetMode));
- the infos layout of VectorEnv._add_info (vector_env.py) and the same-step autoreset of
  SyncVectorEnv.step (gymnasium/vector/sync_vector_env.py): the ending step's info and
  observation go into "final_info" / "final_obs" before the reset's info is added;
- the Env and VectorEnv attributes unwrapped, spec, np_random, np_random_seed (gymnasium/core.py,
  vector_env.py; the seeding of gymnasium/utils/seeding.py).
"""
import enum
import time

import numpy as np
import pytest

import interceptsim as isim
from interceptsim import gym_compat
from conftest import PAPER, paper_scenario


# --- the rules, written out -----------------------------------------------------------------------

def add_info(vector_infos, env_info, i, n):
    """VectorEnv._add_info's rules (gymnasium/vector/vector_env.py): every key of environment i's
    info gets an array over the n environments and a bool mask "_key" (True where that
    environment's info had the key); a dict value recurses into a dict of the same layout;
    "final_obs" is an object array (None where absent); a bool, int or float value makes an array
    of its type (np.zeros(n, dtype=type(value))), anything else (a str) an object array of None.
    One deviation of ours, stated here: run_seed is uint64 (a 64-bit seed overflows int64)."""
    for key, value in env_info.items():
        if key == "final_obs":
            array = vector_infos.get(key)
            if array is None:
                array = np.full(n, None, dtype=object)
            array[i] = value
        elif isinstance(value, dict):
            array = add_info(vector_infos.get(key, {}), value, i, n)
        else:
            array = vector_infos.get(key)
            if array is None:
                if key == "run_seed":
                    array = np.zeros(n, dtype=np.uint64)
                elif type(value) in (int, float, bool):
                    array = np.zeros(n, dtype=type(value))
                else:
                    array = np.full(n, None, dtype=object)
            array[i] = value
        mask = vector_infos.get("_" + key, np.zeros(n, dtype=bool))
        mask[i] = True
        vector_infos[key], vector_infos["_" + key] = array, mask
    return vector_infos


class SameStepReference:
    """Gymnasium's SyncVectorEnv in same-step mode (gymnasium/vector/sync_vector_env.py) over
    single InterceptEnvs: environment i reset with seed + i; a step that ends an episode adds
    {"final_obs": its observation, "final_info": its info} and then resets the environment,
    whose reset observation and info are what the step returns for it."""

    def __init__(self, scenario, n):
        self.envs = [isim.InterceptEnv(scenario) for _ in range(n)]
        self.n = n

    def reset(self, seed):
        infos, obs = {}, []
        for i, e in enumerate(self.envs):
            o, info = e.reset(seed=seed + i)
            obs.append(o)
            infos = add_info(infos, info, i, self.n)
        return np.array(obs), infos

    def policy_actions(self):
        return np.array([e.policy_action() for e in self.envs])

    def step(self, actions):
        infos, obs, rew, term, trunc = {}, [], [], [], []
        for i, (e, a) in enumerate(zip(self.envs, actions)):
            o, r, te, tr, info = e.step(a)
            if te or tr:
                infos = add_info(infos, {"final_obs": o, "final_info": info}, i, self.n)
                o, info = e.reset()
            infos = add_info(infos, info, i, self.n)
            obs.append(o), rew.append(r), term.append(te), trunc.append(tr)
        return np.array(obs), np.array(rew), np.array(term), np.array(trunc), infos


def assert_infos_equal(got, want, where=""):
    assert set(got) == set(want), (where, sorted(set(got) ^ set(want)))
    for k, w in want.items():
        g = got[k]
        if isinstance(w, dict):
            assert isinstance(g, dict), (where, k)
            assert_infos_equal(g, w, f"{where}{k}.")
            continue
        assert isinstance(g, np.ndarray) and g.shape == w.shape and g.dtype == w.dtype, (where, k, g, w)
        if w.dtype == object:
            for a, b in zip(g, w):
                if b is None:
                    assert a is None, (where, k)
                elif isinstance(b, np.ndarray):
                    np.testing.assert_array_equal(a, b)
                else:
                    assert a == b, (where, k, a, b)
        else:
            np.testing.assert_array_equal(g, w, err_msg=f"{where}{k}")


def actions_of(policy, k):
    a = policy.copy()
    a[:, 0] += 0.3 * np.sin(0.1 * k + np.arange(len(a)))  # not only the policy: actions differ per env
    return a


# --- the info key "episode" ----------------------------------------------------------------------

class RecordEpisodeStatisticsRules:
    """gymnasium/wrappers/common.py RecordEpisodeStatistics: sums the rewards and counts the steps
    of an episode; at its end (terminated or truncated) asserts the stats key is not in the info
    and writes info["episode"] = {"r": return, "l": length, "t": seconds since the reset}."""

    def __init__(self, env):
        self.env = env

    def reset(self, **kw):
        self.ret, self.length, self.t0 = 0.0, 0, time.perf_counter()
        return self.env.reset(**kw)

    def step(self, action):
        obs, r, term, trunc, info = self.env.step(action)
        self.ret += r
        self.length += 1
        if term or trunc:
            assert "episode" not in info
            info["episode"] = {"r": self.ret, "l": self.length, "t": round(time.perf_counter() - self.t0, 6)}
        return obs, r, term, trunc, info


class VectorRecordEpisodeStatisticsRules:
    """gymnasium/wrappers/vector/common.py RecordEpisodeStatistics with a same-step environment: it
    reads metadata["autoreset_mode"] (asserting an AutoresetMode), adds every step's rewards to
    each environment's return, and at a step where some episodes end raises ValueError if
    "episode" or "_episode" is already in the infos, else writes infos["episode"] = {"r", "l",
    "t"} (arrays, 0 for the environments that did not end) and infos["_episode"] (which did); an
    ended environment's statistics start again at the next step."""

    def __init__(self, venv):
        mode = venv.metadata["autoreset_mode"]
        assert isinstance(mode, isim.AutoresetMode) and mode == isim.AutoresetMode.SAME_STEP
        self.venv, self.n = venv, venv.num_envs

    def reset(self, **kw):
        self.ret, self.length = np.zeros(self.n), np.zeros(self.n, dtype=int)
        self.t0 = np.full(self.n, time.perf_counter())
        return self.venv.reset(**kw)

    def step(self, actions):
        obs, r, term, trunc, infos = self.venv.step(actions)
        self.ret += r
        self.length += 1
        done = np.logical_or(term, trunc)
        if done.any():
            if "episode" in infos or "_episode" in infos:
                raise ValueError(f"'episode' already in the infos: {sorted(infos)}")
            t = np.round(time.perf_counter() - self.t0, 6)
            infos["episode"] = {"r": np.where(done, self.ret, 0.0), "l": np.where(done, self.length, 0),
                                "t": np.where(done, t, 0.0)}
            infos["_episode"] = done
            self.ret[done], self.length[done], self.t0[done] = 0.0, 0, time.perf_counter()
        return obs, r, term, trunc, infos


def test_the_episode_key_is_left_to_record_episode_statistics():
    env = RecordEpisodeStatisticsRules(isim.InterceptEnv(PAPER))
    obs, info = env.reset(seed=1)
    assert "episode" not in info and info["episode_index"] == 0
    for episode in range(2):
        total, steps = 0.0, 0
        while True:
            obs, r, term, trunc, info = env.step(env.env.policy_action())
            total += r
            steps += 1
            if term or trunc:
                break
        assert info["episode_index"] == episode  # ours, renamed
        assert info["episode"]["r"] == total and info["episode"]["l"] == steps and info["episode"]["t"] >= 0
        obs, info = env.reset()


def test_the_vector_episode_key_is_left_to_record_episode_statistics():
    n = 3
    venv = VectorRecordEpisodeStatisticsRules(isim.VectorInterceptEnv(PAPER, num_envs=n, threads=2))
    _, infos = venv.reset(seed=11)
    assert "episode" not in infos and "_episode" not in infos
    got = [[] for _ in range(n)]
    for k in range(300):  # an episode is ~100-140 ticks: every env ends two
        _, _, _, _, infos = venv.step(actions_of(venv.venv.policy_actions(), k))
        if "_episode" in infos:
            for i in np.flatnonzero(infos["_episode"]):
                got[i].append((infos["episode"]["r"][i], infos["episode"]["l"][i]))
    # Per environment, the returns and lengths of the single environment's episodes.
    for i in range(n):
        env = RecordEpisodeStatisticsRules(isim.InterceptEnv(PAPER))
        env.reset(seed=11 + i)
        want = []
        for k in range(300):
            a = env.env.policy_action()
            a[0] += 0.3 * np.sin(0.1 * k + i)
            _, _, term, trunc, info = env.step(a)
            if term or trunc:
                want.append((info["episode"]["r"], info["episode"]["l"]))
                env.reset()
        assert len(want) >= 2 and got[i] == want


# --- the vector environment's attributes -----------------------------------------------------------

def test_vector_attributes_are_gymnasiums():
    n = 4
    venv = isim.VectorInterceptEnv(PAPER, num_envs=n, threads=2)
    single = isim.InterceptEnv(PAPER)
    assert venv.num_envs == n
    assert venv.single_observation_space == single.observation_space
    assert venv.single_action_space == single.action_space
    # Batched Boxes: num_envs rows of the single space's bounds.
    assert venv.observation_space.shape == (n, 4) and venv.action_space.shape == (n, 2)
    np.testing.assert_array_equal(venv.observation_space.low, np.tile(single.observation_space.low, (n, 1)))
    np.testing.assert_array_equal(venv.action_space.high, np.tile(single.action_space.high, (n, 1)))
    # metadata["autoreset_mode"]: the enum member (AutoresetMode.SAME_STEP, value "SameStep"), not a
    # string: Gymnasium's vector wrappers assert isinstance(..., AutoresetMode).
    mode = venv.metadata["autoreset_mode"]
    assert isinstance(mode, enum.Enum) and mode is isim.AutoresetMode.SAME_STEP
    assert (mode.name, mode.value) == ("SAME_STEP", "SameStep")
    if isim.HAVE_GYMNASIUM and hasattr(gym_compat._gym.vector, "AutoresetMode"):  # pragma: no cover
        assert mode is gym_compat._gym.vector.AutoresetMode.SAME_STEP
    assert venv.render_mode is None and venv.spec is None and venv.unwrapped is venv
    # np_random: a Generator; reset(seed=S) seeds it as gymnasium.utils.seeding.np_random(S) does.
    assert isinstance(venv.np_random, np.random.Generator)
    venv.reset(seed=5)
    assert venv.np_random_seed == 5
    np.testing.assert_array_equal(venv.np_random.random(3),
                                  np.random.Generator(np.random.PCG64(np.random.SeedSequence(5))).random(3))
    # close(): closed turns True; closing again does nothing; a closed env refuses to step.
    assert venv.closed is False
    venv.close()
    assert venv.closed is True
    venv.close()
    with pytest.raises(RuntimeError, match="closed"):
        venv.step(np.zeros((n, 2)))


def test_env_attributes_are_gymnasiums():
    env = isim.InterceptEnv(PAPER)
    assert env.unwrapped is env and env.spec is None and env.render_mode is None
    assert "rgb_array" in env.metadata["render_modes"]
    assert isinstance(env.np_random, np.random.Generator)
    env.reset(seed=7)
    assert env.np_random_seed == 7
    np.testing.assert_array_equal(env.np_random.random(3),
                                  np.random.Generator(np.random.PCG64(np.random.SeedSequence(7))).random(3))
    env.np_random = np.random.default_rng(1)  # assigned directly: the seed is unknown, -1
    assert env.np_random_seed == -1
    env.reset()  # no seed: np_random is kept
    assert env.np_random_seed == -1
    with isim.InterceptEnv(PAPER) as e:
        e.reset(seed=1)
    with pytest.raises(RuntimeError):
        e.step(np.zeros(2))
    e.close()  # again: nothing


def test_the_bases_are_gymnasiums_or_stand_ins_with_the_same_attributes():
    if isim.HAVE_GYMNASIUM:  # pragma: no cover - not installed here
        assert isinstance(isim.InterceptEnv(PAPER), gym_compat._gym.Env)
    else:
        assert gym_compat.EnvBase is gym_compat.Env and issubclass(isim.InterceptEnv, gym_compat.Env)
    if gym_compat.HAVE_GYMNASIUM_1:  # pragma: no cover
        assert issubclass(isim.VectorInterceptEnv, gym_compat._gym.vector.VectorEnv)
    else:
        assert issubclass(isim.VectorInterceptEnv, gym_compat.VectorEnv)
    # The stand-ins themselves: Gymnasium's attributes and defaults.
    e, v = gym_compat.Env(), gym_compat.VectorEnv()
    for obj in (e, v):
        assert obj.unwrapped is obj and obj.spec is None and obj.render_mode is None
        assert isinstance(obj.np_random, np.random.Generator) and isinstance(obj.np_random_seed, int)
        obj.reset(seed=3)
        assert obj.np_random_seed == 3
        with pytest.raises(ValueError):
            obj.reset(seed=-1)
    assert e.metadata == {"render_modes": []} and v.metadata == {} and v.closed is False
    v.close()
    assert v.closed


# --- infos and same-step autoreset -----------------------------------------------------------------

def test_vector_infos_are_gymnasiums_same_step_layout():
    n, seed = 3, 11
    venv = isim.VectorInterceptEnv(PAPER, num_envs=n, threads=2)
    ref = SameStepReference(PAPER, n)
    obs, infos = venv.reset(seed=seed)
    ref_obs, ref_infos = ref.reset(seed)
    np.testing.assert_array_equal(obs, ref_obs)
    assert_infos_equal(infos, ref_infos, "reset.")
    # The same info keys from single and vector resets (a vector key k with its mask _k).
    single_keys = set(isim.InterceptEnv(PAPER).reset(seed=seed)[1])
    assert {k for k in infos if not k.startswith("_")} == single_keys
    assert {k for k in infos if k.startswith("_")} == {"_" + k for k in single_keys}
    assert all(infos["_" + k].all() for k in single_keys)
    ended = 0
    last_obs = obs
    for k in range(300):
        a = actions_of(venv.policy_actions(), k)
        np.testing.assert_array_equal(a, actions_of(ref.policy_actions(), k))
        obs, r, term, trunc, infos = venv.step(a)
        ref_out = ref.step(a)
        for x, y in zip((obs, r, term, trunc), ref_out[:4]):
            np.testing.assert_array_equal(x, y)
        assert_infos_equal(infos, ref_out[4], f"step {k}.")
        done = term | trunc
        final_keys = {"final_obs", "_final_obs", "final_info", "_final_info"}
        if not done.any():
            assert not final_keys & set(infos)  # only at a step that ends an episode
            # Every regular key in every environment's info: masks all True.
            assert all(infos[m].all() for m in infos if m.startswith("_"))
        else:
            ended += done.sum()
            # Masks True exactly for the environments that ended.
            np.testing.assert_array_equal(infos["_final_obs"], done)
            np.testing.assert_array_equal(infos["_final_info"], done)
            # final_obs: an object array, the ended episodes' last observations, None elsewhere.
            assert infos["final_obs"].dtype == object and infos["final_obs"].shape == (n,)
            fi = infos["final_info"]
            assert isinstance(fi, dict)  # a dict of arrays with masks, not a list of dicts
            for i in range(n):
                if not done[i]:
                    assert infos["final_obs"][i] is None
                    continue
                assert isinstance(infos["final_obs"][i], np.ndarray) and infos["final_obs"][i].shape == (4,)
                for key in ("termination", "hit", "miss_distance_m", "episode_index", "t_s"):
                    assert fi["_" + key][i]
                assert fi["termination"][i] == "hit" and fi["hit"][i] and fi["miss_distance_m"][i] < 0.5
                # The step's own row is the NEXT episode's first: its reset observation and info.
                assert infos["episode_index"][i] == fi["episode_index"][i] + 1
                assert infos["t_s"][i] < fi["t_s"][i]
                assert not np.array_equal(obs[i], infos["final_obs"][i])
            np.testing.assert_array_equal(fi["_termination"], done)
        last_obs = obs
    assert ended >= n and last_obs.shape == (n, 4)


def test_a_run_error_at_reset_is_in_the_infos_with_its_mask(work):
    # A sampled negative mass is invalid: such an episode's run fails at its reset, whose info
    # says so (termination, message, hit) for that environment only; its first step ends it.
    p = paper_scenario(work, name="bad_mass")
    p.write_text(p.read_text().replace("    target.position_ned_m[2]: {uniform: [-15, -11]}\n",
                                       "    target.position_ned_m[2]: {uniform: [-15, -11]}\n"
                                       "    vehicle.mass_kg: {choice: [1.1, 1.1, -1.0]}\n"))
    n = 3
    venv = isim.VectorInterceptEnv(p, num_envs=n, threads=2)
    ref = SameStepReference(p, n)
    obs, infos = venv.reset(seed=3)
    ref_obs, ref_infos = ref.reset(3)
    np.testing.assert_array_equal(obs, ref_obs)
    assert_infos_equal(infos, ref_infos, "reset.")
    errors = 0
    for k in range(400):
        a = venv.policy_actions()
        np.testing.assert_array_equal(a, np.array([np.zeros(2) if e._core.episode_over else e.policy_action()
                                                   for e in ref.envs]))
        out = venv.step(a)
        ref_out = ref.step(a)
        for x, y in zip(out[:4], ref_out[:4]):
            np.testing.assert_array_equal(x, y)
        assert_infos_equal(out[4], ref_out[4], f"step {k}.")
        if "_termination" in out[4]:  # a reset that failed: only there, with its mask
            for i in np.flatnonzero(out[4]["_termination"]):
                assert out[4]["termination"][i] == "run_error" and "invalid" in out[4]["message"][i]
                errors += 1
    assert errors > 0
