"""Throughput of RL fine-tuning on one scenario, each figure over --repeats runs (median, min, max):

  env_only    environment steps per second of VectorInterceptEnv alone (the scenario policy's
              actions, computed in C++), the ceiling of any trainer on it;
  rollout     steps per second of PPO's rollouts (the actor's sampled actions, the critic's values,
              the environments), from the trainer's own clock;
  end_to_end  steps per second of PPO training, learning updates included (every update trains
              the actor; the guard is off: its episodes are evaluation, at env_only's rate).

    build/venv/bin/python -m isim_rl.bench --scenario scenarios/moving_target.yaml --repeats 3

With several --backends the trainers run in turn (A B A B ...), so that a drifting machine slows
them alike. Prints a table, or JSON with --json.
"""
import argparse
import json
import math
import statistics
import sys
import time

import numpy as np

import interceptsim

from . import actor as actor_mod
from . import ppo


def env_only(scenario, num_envs, threads, steps, seed=1):
    env = interceptsim.VectorInterceptEnv(scenario, num_envs, threads=threads)
    try:
        env.reset(seed=seed)
        n = max(1, steps // num_envs)
        t0 = time.perf_counter()
        for _ in range(n):
            env.step(env.policy_actions())
        return n * num_envs / (time.perf_counter() - t0)
    finally:
        env.close()


def train_once(scenario, policy_file, steps, backend, num_envs, threads, seed=1):
    actor = actor_mod.from_policy_json(policy_file, math.log(ppo.PPOConfig.init_std))
    # The PPO loop itself: every update trains the actor, no guard episodes (their cost is the
    # evaluator's, measured by env_only's rate; docs/performance.md).
    cfg = ppo.PPOConfig(total_steps=steps, num_envs=num_envs, env_threads=threads, backend=backend, seed=seed,
                        progress=False, critic_warmup_updates=0, guard_every=0)
    _, _, history = ppo.train(scenario, actor, cfg)
    last = history[-1]
    return last["env_steps"] / last["rollout_s"], last["env_steps"] / last["wall_s"]


def spread(values):
    return {"median": statistics.median(values), "min": min(values), "max": max(values), "runs": list(values)}


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m isim_rl.bench", description=__doc__.split("\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--scenario", default=f"{interceptsim.DATA_DIR}/scenarios/moving_target.yaml", help="scenario YAML file")
    ap.add_argument("--policy-file", default=f"{interceptsim.DATA_DIR}/policy/networks/paper_ibvs.json",
                    help="the actor's initial weights")
    ap.add_argument("--steps", type=int, default=20480, help="environment steps per measurement")
    ap.add_argument("--repeats", type=int, default=3, help="measurements of each figure")
    ap.add_argument("--num-envs", type=int, default=ppo.PPOConfig.num_envs, help="environments stepped together")
    ap.add_argument("--env-threads", type=int, default=None, help="C++ worker threads (default: min(num_envs, CPUs))")
    ap.add_argument("--backends", default="auto", help="comma-separated trainer backends (auto, native, torch)")
    ap.add_argument("--json", action="store_true", help="print JSON instead of a table")
    args = ap.parse_args(argv)
    if args.steps < 1 or args.repeats < 1 or args.num_envs < 1:
        ap.error("--steps, --repeats and --num-envs must be >= 1")
    backends = [b.strip() for b in args.backends.split(",") if b.strip()]
    for b in backends:
        if b not in ("auto", "native", "torch"):
            ap.error(f"--backends: unknown backend {b!r} (auto, native, torch)")
    env_rates, rollout, e2e = [], {b: [] for b in backends}, {b: [] for b in backends}
    for _ in range(args.repeats):
        env_rates.append(env_only(args.scenario, args.num_envs, args.env_threads, args.steps))
        for b in backends:
            r, e = train_once(args.scenario, args.policy_file, args.steps, b, args.num_envs, args.env_threads)
            rollout[b].append(r)
            e2e[b].append(e)
    result = {"scenario": args.scenario, "steps": args.steps, "num_envs": args.num_envs,
              "env_threads": args.env_threads, "native_available": ppo.native.AVAILABLE,
              "env_only_steps_per_s": spread(env_rates),
              "backends": {b: {"rollout_steps_per_s": spread(rollout[b]), "end_to_end_steps_per_s": spread(e2e[b]),
                               "end_to_end_over_env_only": statistics.median(e2e[b]) / statistics.median(env_rates)}
                           for b in backends}}
    if args.json:
        print(json.dumps(result, indent=1))
        return 0
    fmt = lambda s: f"{s['median']:>9,.0f} ({s['min']:,.0f}-{s['max']:,.0f})"
    print(f"{args.scenario}: {args.num_envs} environments, {args.steps:,} steps per run, {args.repeats} runs; "
          f"median (min-max) steps/s")
    print(f"  env only                {fmt(result['env_only_steps_per_s'])}")
    for b in backends:
        r = result["backends"][b]
        print(f"  {b:7s} rollout         {fmt(r['rollout_steps_per_s'])}")
        print(f"  {b:7s} end to end      {fmt(r['end_to_end_steps_per_s'])}  ({r['end_to_end_over_env_only']:.2f} of env only)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
