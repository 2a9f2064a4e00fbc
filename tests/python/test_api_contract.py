"""The Gymnasium API contract of InterceptEnv: spaces, reset/step types and shapes, seeding,
terminated vs truncated, render()."""
import numpy as np
import pytest

import interceptsim as isim
from conftest import PAPER, fly_episode, paper_scenario


def test_spaces_have_shape_dtype_and_bounds():
    env = isim.InterceptEnv(PAPER)
    o, a = env.observation_space, env.action_space
    assert o.shape == (4,) and o.dtype == np.float64
    assert a.shape == (2,) and a.dtype == np.float64
    # p̄ unbounded, v_z in [0, forward speed], c_z >= 0 (here policy.distance fixed at 10 m: exactly
    # 10, test_spaces.py has the other sources); lateral speeds within rl.action.max_lateral_mps.
    assert np.all(np.isinf(o.low[:2])) and o.low[2] == 0 and o.high[2] == 15 and o.low[3] >= 0
    assert o.low[3] == o.high[3] == 10
    np.testing.assert_array_equal(a.low, [-10, -10])
    np.testing.assert_array_equal(a.high, [10, 10])


def test_extras_and_yaw_action_change_the_spaces(work):
    p = paper_scenario(work, extra="rl:\n  observation: {box_size: true, detection_age: true, body_rates: true}\n"
                                   "  action: {mode: lateral_yaw, max_lateral_mps: 6, max_yaw_rate_degps: 90}\n")
    env = isim.InterceptEnv(p)
    assert env.observation_space.shape == (10,)
    assert env.action_space.shape == (3,)
    np.testing.assert_allclose(env.action_space.high, [6, 6, np.pi / 2])
    obs, _ = env.reset(seed=0)
    assert obs.shape == (10,) and obs.dtype == np.float64
    assert obs[4] > 0 and obs[5] > 0          # box width, height (px)
    assert 0 <= obs[6] < 0.2                  # detection age: within two camera frames
    obs2, *_ = env.step(np.zeros(3))
    assert np.all(np.isfinite(obs2))


def test_reset_and_step_return_gymnasium_types():
    env = isim.InterceptEnv(PAPER)
    obs, info = env.reset(seed=1)
    assert isinstance(obs, np.ndarray) and obs.shape == env.observation_space.shape
    assert isinstance(info, dict) and info["episode_index"] == 0
    assert obs in env.observation_space
    # The first agent tick is at policy.start_s (1 s) or later, with a detection.
    assert info["t_s"] == pytest.approx(1.0, abs=1e-12) and obs[2] == 0.0 and obs[3] == 10.0
    out = env.step(env.action_space.sample())
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
    assert isinstance(info, dict)
    # One step is one policy tick: 1/30 s; the forward speed ramps up 15 m/s in 3 s.
    assert info["t_s"] == pytest.approx(1.0 + 1 / 30, abs=1e-12)
    assert obs[2] == pytest.approx(15 * (1 / 30) / 3, rel=1e-12)


def test_reset_with_a_seed_is_deterministic():
    def roll(seed):
        env = isim.InterceptEnv(PAPER)
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        seq = [obs]
        for _ in range(40):
            obs, r, term, trunc, _ = env.step(rng.uniform(-2, 2, size=2))
            seq.append(np.append(obs, r))
            if term or trunc:
                break
        return np.concatenate(seq)
    a, b, c = roll(5), roll(5), roll(6)
    np.testing.assert_array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_unseeded_reset_goes_on_to_the_next_episode():
    env = isim.InterceptEnv(PAPER)
    _, i0 = env.reset(seed=2)
    _, i1 = env.reset()
    _, i2 = env.reset(seed=2)
    assert (i0["episode_index"], i1["episode_index"], i2["episode_index"]) == (0, 1, 0)
    assert i0["run_seed"] == i2["run_seed"] != i1["run_seed"]


def test_a_hit_terminates_and_a_time_limit_truncates(work):
    # The paper policy on the paper scenario: every episode ends in a hit, terminated.
    env = isim.InterceptEnv(PAPER)
    steps, ret, info, _ = fly_episode(env, seed=1)
    assert info["termination"] == "hit" and info["hit"]
    # The last step's reward has the hit bonus (10) less 5 per metre of the miss (< 0.15 m).
    assert steps > 50
    # Cut at 2 s (1 s after the start): the duration ends the episode, truncated, not terminated.
    short = isim.InterceptEnv(paper_scenario(work, name="short", duration=2))
    _, _ = short.reset(seed=1)
    while True:
        _, r, term, trunc, info = short.step(short.policy_action())
        if term or trunc:
            break
    assert trunc and not term and info["termination"] == "completed"


def test_rewards_follow_the_rl_section(work):
    # Only the end terms: hit bonus 7, nothing per metre; image-error weight 0 -> the return is 7.
    p = paper_scenario(work, extra="rl:\n  reward: {image_error_weight: 0, hit_bonus: 7, miss_penalty_per_m: 0}\n")
    _, ret, info, _ = fly_episode(isim.InterceptEnv(p), seed=1)
    assert info["hit"] and ret == pytest.approx(7.0, abs=0)
    # Only the image term: the return is -sum |p̄|² over the observations after each action.
    p = paper_scenario(work, name="img", extra="rl:\n  reward: {image_error_weight: 2, hit_bonus: 0, miss_penalty_per_m: 0}\n")
    env = isim.InterceptEnv(p)
    obs, _ = env.reset(seed=1)
    expected = total = 0.0
    while True:
        obs, r, term, trunc, info = env.step(env.policy_action())
        total += r
        if term or trunc:
            break
        expected -= 2 * (obs[0] ** 2 + obs[1] ** 2)
    assert total == pytest.approx(expected, rel=1e-12)


def test_render_returns_the_onboard_frame_when_the_sensor_renders(work):
    env = isim.InterceptEnv(paper_scenario(work, name="rendered", sensor="render"), render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    assert frame is not None and frame.dtype == np.uint8 and frame.shape == (720, 1280, 3)
    # The balloon is red: some pixels are far redder than green and blue.
    red = (frame[..., 0].astype(int) - np.maximum(frame[..., 1], frame[..., 2])) > 80
    assert red.sum() > 4
    assert isim.InterceptEnv(PAPER, render_mode="rgb_array").render() is None  # oracle: no frame
    env.close()
    with pytest.raises(RuntimeError):
        env.step(np.zeros(2))
