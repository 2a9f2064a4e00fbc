"""Throughput of the RL environments (a benchmark, not a test):

    build/venv/bin/python -m interceptsim.bench [--scenario FILE] [--steps N] [--repeats R]

For num_envs 1, 8 and 32 it steps VectorInterceptEnv with the scenario policy's actions
(policy_actions(), the paper network in C++) on 1 and 2 threads and reports environment steps
per second (one step = one policy tick of one environment), the best of R repetitions. The
reference is the C++ loop flying the same episodes as `batch` does (fly_runs_native): its agent
ticks per second on one thread. overhead = (C++ ticks/s) / (environment steps/s on 1 thread) - 1,
the cost of driving the loop from Python one tick at a time.
"""
import argparse
import json
import os
import time

import numpy as np

from . import _core
from .env import VectorInterceptEnv


def _env_rate(path, num_envs, threads, steps, seed):
    venv = VectorInterceptEnv(path, num_envs=num_envs, threads=threads)
    venv.reset(seed=seed)
    t0 = time.perf_counter()
    done = 0
    while done < steps:
        venv.step(venv.policy_actions())
        done += num_envs
    return done / (time.perf_counter() - t0)


def _native_rate(path, episodes, seed):
    # The same episodes through one environment (counts their agent ticks), then in C++ alone.
    venv = VectorInterceptEnv(path, num_envs=1, threads=1)
    venv.reset(seed=seed)
    ticks = ended = 0
    while ended < episodes:
        _, _, term, trunc, _ = venv.step(venv.policy_actions())
        ticks += 1
        ended += int(term[0] or trunc[0])
    seconds = _core.fly_runs_native(path, seed, episodes)
    return ticks / seconds, ticks


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m interceptsim.bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default=None,
                    help="scenario file (default: the shipped scenarios/paper_balloon_15ms.yaml)")
    ap.add_argument("--steps", type=int, default=20000, help="environment steps per measurement (default 20000)")
    ap.add_argument("--repeats", type=int, default=3, help="repetitions; the best is reported (default 3)")
    ap.add_argument("--seed", type=int, default=1, help="episode seed (default 1)")
    args = ap.parse_args(argv)
    path = args.scenario or os.path.join(_core.data_dir, "scenarios", "paper_balloon_15ms.yaml")
    if not os.path.exists(path):
        ap.error(f"no scenario file {path} (give --scenario)")
    if args.steps < 1 or args.repeats < 1:
        ap.error("--steps and --repeats must be >= 1")
    out = {"scenario": os.path.abspath(path), "repeats": args.repeats, "steps": args.steps}
    episodes = max(1, args.steps // 130)
    configs = [(n, t) for t in (1, 2) for n in (1, 8, 32)]
    native, env = [], {c: [] for c in configs}
    # Interleaved (the reference next to each measurement), so that a drifting machine moves both.
    for _ in range(args.repeats):
        native.append(_native_rate(path, episodes, args.seed)[0])
        for n, t in configs:
            env[(n, t)].append(_env_rate(path, n, t, args.steps, args.seed))
    out["native_ticks_per_second"] = max(native)
    out["native_ticks_per_second_spread"] = [min(native), max(native)]
    for n, t in configs:
        out[f"env_steps_per_second_n{n}_t{t}"] = max(env[(n, t)])
        out[f"env_steps_per_second_n{n}_t{t}_spread"] = [min(env[(n, t)]), max(env[(n, t)])]
    for n in (1, 8, 32):
        out[f"overhead_n{n}"] = out["native_ticks_per_second"] / out[f"env_steps_per_second_n{n}_t1"] - 1
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
