"""Shared paths for the interceptsim package tests (set by ctest; see CMakeLists.txt)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("ISIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("ISIM_CLI", "")
PAPER = SOURCE / "scenarios" / "paper_balloon_15ms.yaml"
DATA = SOURCE / "tests" / "scenarios" / "data"


@pytest.fixture
def work(tmp_path):
    return tmp_path


def write_scenario(directory, name, text):
    p = pathlib.Path(directory) / name
    p.write_text(text)
    return p


# The paper scenario, shortened or changed per test; policy file relative to the source tree.
PAPER_BODY = """\
name: {name}
vehicle: {source}/scenarios/vehicles/paper_quad.yaml
duration_s: {duration}
initial: {{position_ned_m: [0, 0, -10]}}
target: {{present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}}
camera: {{rate_hz: 10, latency_s: 0.0}}
sensor: {{source: {sensor}, conversion: exact, oracle: {{pixel_noise_px: 1.0, dropout_probability: 0.02}}}}
policy:
  type: paper_nn
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  distance: {{source: fixed, fixed_m: 10}}
  params: {{policy_file: {source}/policy/networks/paper_ibvs.json}}
campaign:
  runs: 20
  seed: 3
  vary:
    target.position_ned_m[0]: {{uniform: [35, 45]}}
    target.position_ned_m[1]: {{uniform: [-8, 8]}}
    target.position_ned_m[2]: {{uniform: [-15, -11]}}
{extra}"""


def paper_scenario(directory, name="paper_short", duration=12, sensor="oracle", extra=""):
    return write_scenario(directory, name + ".yaml",
                          PAPER_BODY.format(name=name, source=SOURCE, duration=duration, sensor=sensor,
                                            extra=extra))


def fly_episode(env, seed=None):
    """Flies one episode with the scenario's own policy; returns (steps, return, last info, obs list)."""
    obs, info = env.reset(seed=seed)
    total, steps, seen = 0.0, 0, [obs]
    while True:
        obs, r, term, trunc, info = env.step(env.policy_action() if not info.get("termination") else
                                             env.action_space.low * 0)
        total += r
        steps += 1
        seen.append(obs)
        if term or trunc:
            return steps, total, info, seen
