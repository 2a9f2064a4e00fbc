"""An episode of InterceptEnv flown with the scenario's own policy is the run `interceptsim fly`
and `interceptsim batch` fly: the same miss distance to 1e-9 m (in fact to the bit)."""
import json
import os
import subprocess

import numpy as np
import pytest

import interceptsim as isim
from conftest import CLI, PAPER, fly_episode, paper_scenario


@pytest.mark.parametrize("episode", [0, 1, 2])
def test_episode_equals_the_cli_fly_of_its_scenario_and_seed(work, episode):
    env = isim.InterceptEnv(PAPER)
    env.reset(seed=1)  # the campaign's seed: episode e is batch row e
    for _ in range(episode):
        env.reset()
    yaml_text = env.episode_scenario_yaml()
    # The episode flown by the scenario's policy through the environment ...
    _, _, info, _ = _fly_current(env)
    # ... and the CLI's fly of the episode's resolved scenario with the episode's seed.
    scenario = work / "episode.yaml"
    scenario.write_text(yaml_text)
    out = work / "fly"
    subprocess.run([CLI, "fly", str(scenario), "--seed", str(info["run_seed"]), "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL)
    result = json.loads((out / "result.json").read_text())
    assert info["termination"] == result["termination"]
    assert info["hit"] == result["hit"]
    assert abs(info["miss_distance_m"] - result["miss_distance_m"]) <= 1e-9
    assert info["t_s"] == pytest.approx(result["t_end_s"], abs=1e-12)


def _fly_current(env):
    steps, total = 0, 0.0
    while True:
        _, r, term, trunc, info = env.step(env.policy_action())
        steps += 1
        total += r
        if term or trunc:
            return steps, total, info, None


def test_episodes_equal_the_batch_rows_and_fly_of_each_run(work):
    rows = isim.batch(PAPER, runs=6, jobs=2)
    env = isim.InterceptEnv(PAPER)
    env.reset(seed=1)
    for e, row in enumerate(rows):
        if e:
            env.reset()
        _, _, info, _ = _fly_current(env)
        assert row["run"] == e and info["run_index"] == e
        assert info["termination"] == row["termination"]
        assert abs(info["miss_distance_m"] - row["miss_distance_m"]) <= 1e-9
        result, trajectory = isim.fly(PAPER, run=e)
        assert result["miss_distance_m"] == info["miss_distance_m"]
        assert result["seed"] == info["run_seed"]
        # The log is at 100 Hz; the run ends between two of its samples.
        assert result["t_end_s"] - 0.01 < trajectory["t_s"][-1] <= result["t_end_s"]


def test_a_paused_loop_does_the_same_arithmetic_with_every_sensor_and_integrator(work):
    # The rendered camera and the detector in the loop, and CVODE: still the run fly flies.
    for name, extra, sensor in [("rendered", "", "render"), ("cvode", "integrator: {type: cvode}\n", "oracle")]:
        p = paper_scenario(work, name=name, sensor=sensor, extra=extra)
        env = isim.InterceptEnv(p)
        env.reset(seed=3)
        _, _, info, _ = _fly_current(env)
        result, _ = isim.fly(p, run=0)
        assert result["termination"] == info["termination"]
        assert result["miss_distance_m"] == info["miss_distance_m"]


def test_policy_file_command_is_the_paper_policy_action():
    env = isim.InterceptEnv(PAPER)
    obs, _ = env.reset(seed=4)
    net = isim.PolicyFile(os.path.join(os.environ["ISIM_SOURCE_DIR"], "policy/networks/paper_ibvs.json"))
    for _ in range(60):
        # paper_nn clamps v_z to [0.1, 15] and c_z to [0.5, 50] before the networks.
        x = np.array([[obs[0], obs[1], np.clip(obs[2], 0.1, 15), np.clip(obs[3], 0.5, 50)]])
        a = env.policy_action()
        np.testing.assert_array_equal(net.command(x)[0], a)
        obs, _, term, trunc, _ = env.step(a)
        if term or trunc:
            break
