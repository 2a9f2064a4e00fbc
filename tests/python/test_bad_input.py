"""Bad input raises interceptsim.InputError (a ValueError) with the CLI's message, or ValueError /
RuntimeError for misuse of the API; never a crash."""
import numpy as np
import pytest

import interceptsim as isim
from conftest import DATA, PAPER, paper_scenario, write_scenario


def test_input_error_is_a_value_error():
    assert issubclass(isim.InputError, ValueError)


@pytest.mark.parametrize("name, where", [
    ("camera_rate_inf.yaml", ":5:19: key 'camera.rate_hz': must be finite"),
    ("camera_latency_inf.yaml", "key 'camera.latency_s': must be finite"),
    ("vary_nan_bound.yaml", "key 'campaign.vary.target.position_ned_m[1]'"),
    ("unknown_key.yaml", "unknown key"),
    ("missing_policy_file.yaml", "policy"),
])
def test_hostile_scenarios_raise_the_clis_message(name, where):
    for call in (isim.load_scenario, isim.validate_scenario, isim.InterceptEnv,
                 lambda p: isim.VectorInterceptEnv(p, 2), lambda p: isim.fly(p)):
        with pytest.raises(isim.InputError) as e:
            call(DATA / name)
        assert str(DATA / name) in str(e.value) and where in str(e.value)


def test_missing_file_and_rl_section_errors(work):
    with pytest.raises(isim.InputError, match="nope.yaml"):
        isim.InterceptEnv(work / "nope.yaml")
    p = paper_scenario(work, extra="rl:\n  action: {mode: sideways}\n")
    with pytest.raises(isim.InputError, match="rl.action.mode"):
        isim.InterceptEnv(p)
    p = paper_scenario(work, name="neg", extra="rl:\n  reward: {miss_penalty_per_m: -1}\n")
    with pytest.raises(isim.InputError, match="rl.reward.miss_penalty_per_m"):
        isim.InterceptEnv(p)


def test_scenarios_an_agent_cannot_fly(work):
    with pytest.raises(isim.InputError, match="policy.type"):
        isim.InterceptEnv(isim_source("scenarios/velocity_step.yaml"))


def isim_source(rel):
    import os
    return os.path.join(os.environ["ISIM_SOURCE_DIR"], rel)


def test_misuse_of_the_api():
    env = isim.InterceptEnv(PAPER)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))  # before any reset
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"difficulty": 3})
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="render_mode"):
        isim.InterceptEnv(PAPER, render_mode="human")
    with pytest.raises(ValueError, match="num_envs"):
        isim.VectorInterceptEnv(PAPER, num_envs=0)
    with pytest.raises(ValueError, match="threads"):
        isim.VectorInterceptEnv(PAPER, num_envs=2, threads=0)
    with pytest.raises(isim.InputError, match="run 999"):
        isim.fly(PAPER, run=999)
    with pytest.raises(isim.InputError, match="PolicyFile|missing|exist|nope"):
        isim.PolicyFile("/nope/policy.json")


def test_step_after_the_end_asks_for_a_reset(work):
    env = isim.InterceptEnv(paper_scenario(work, name="short", duration=1.5))
    env.reset(seed=0)
    while True:
        *_, term, trunc, info = env.step(np.zeros(2))
        if term or trunc:
            break
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
