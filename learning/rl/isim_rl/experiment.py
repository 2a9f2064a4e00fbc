"""The experiment of the paper's next step: PPO fine-tuning from the Lyapunov initialisation
against a random initialisation, same budget, several seeds, on one scenario; learning curves,
a table, and the re-verification of every fine-tuned network.

    build/venv/bin/python -m isim_rl.experiment \\
        --scenario scenarios/moving_target.yaml --seeds 1 2 3 --steps 150000 --out docs/rl_experiment

Each training is `python3 -m isim_rl train` (its own process, two at a time), evaluated on the
same held-out campaign every --eval-every steps; then `interceptsim verify` runs on the initial
network and on every fine-tuned one. With --lyapunov-penalty P a third arm trains from the
Lyapunov start with the Lyapunov reward term (rl.reward.lyapunov_penalty = P). Writes OUT/runs/<init>_<seed>/ (curve.csv, actor.pt,
policy.json, verify/), OUT/curves.png, OUT/table.md and OUT/summary.json. Run again on the same
OUT, it keeps every training whose policy.json exists and starts the others over (train --force).
--steps is rounded up to whole rollouts as train rounds it (summary.json: steps, steps_taken).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import pathlib
import subprocess
import sys

from .__main__ import HelpFormatter
from .evaluate import wilson_interval

import interceptsim

SOURCE = pathlib.Path(interceptsim.DATA_DIR)
PAPER_POLICY = SOURCE / "policy" / "networks" / "paper_ibvs.json"
INITS = ("lyapunov", "random")
PENALISED = "lyapunov_penalised"  # the Lyapunov start, trained with the Lyapunov reward term


def _train(args, init, seed, out, scenario):
    cmd = [sys.executable, "-m", "isim_rl", "train", "--scenario", str(scenario),
           "--init", "random" if init == "random" else "lyapunov",
           "--steps", str(args.steps), "--seed", str(seed), "--out", str(out), "--eval-every",
           str(args.eval_every), "--eval-episodes", str(args.eval_episodes), "--no-progress",
           "--env-threads", "1", "--force"]  # out has no policy.json: an unfinished run, started over
    with open(out.parent / f"{out.name}.log", "w") as log:
        subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    return init, seed


def _verify(cli, policy, out):
    subprocess.run([cli, "verify", str(policy), "--out", str(out), "--no-plots", "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    v = json.loads((out / "verify.json").read_text())["full_roi"]
    return {"x": v["x"]["violation_fraction"], "y": v["y"]["violation_fraction"]}


def _curve(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["eval_success_rate"]:
                rows.append({"steps": int(r["env_steps"]), "success": float(r["eval_success_rate"]),
                             "cep": float(r["eval_cep_m"]), "ret": float(r["eval_return_mean"])})
    return rows


def _first_reaching(curve, level):
    for r in curve:
        if r["success"] >= level:
            return r["steps"]
    return None


def _plot(curves, initial, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    colours = {"lyapunov": "tab:blue", "random": "tab:red", PENALISED: "tab:green"}
    for (init, seed), c in sorted(curves.items()):
        x = [r["steps"] for r in c]
        for ax, key in zip(axes, ("success", "cep", "ret")):
            ax.plot(x, [r[key] for r in c], color=colours[init], alpha=0.8, lw=1.2,
                    label=f"{init} init" if seed == min(s for i, s in curves if i == init) else None)
    axes[0].axhline(initial, color="k", ls="--", lw=0.8, label="initial (paper) policy")
    axes[0].set_ylabel("held-out success rate")
    axes[1].set_ylabel("held-out CEP of the closest approach (m)")
    axes[1].set_yscale("log")
    axes[2].set_ylabel("held-out mean return")
    for ax in axes:
        ax.set_xlabel("environment steps")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle("PPO from the Lyapunov initialisation vs from a random one (each line one seed)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def _parser():
    ap = argparse.ArgumentParser(prog="python3 -m isim_rl.experiment", description=__doc__.split("\n\n")[0],
                                 formatter_class=HelpFormatter)
    ap.add_argument("--scenario", required=True, type=pathlib.Path, help="scenario YAML file")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3], help="training seeds of every arm")
    ap.add_argument("--steps", type=int, default=150000,
                    help="environment steps per training (isim_rl train --steps: rounded up to whole rollouts)")
    ap.add_argument("--eval-every", type=int, default=10000, help="held-out evaluation every M environment steps")
    ap.add_argument("--eval-episodes", type=int, default=200, help="episodes of each held-out evaluation")
    ap.add_argument("--jobs", type=int, default=2, help="trainings at a time")
    ap.add_argument("--lyapunov-penalty", type=float, default=0.0,
                    help="> 0: a third arm, the Lyapunov start trained with rl.reward.lyapunov_penalty set to "
                         "this (per tick where D + eta W > 0), to compare what fine-tuning keeps of the property")
    ap.add_argument("--cli", default=str(SOURCE / "build" / "bin" / "interceptsim"), help="interceptsim binary")
    ap.add_argument("--out", required=True, type=pathlib.Path,
                    help="output directory; trainings whose OUT/runs/<init>_<seed>/policy.json exists are kept")
    return ap


def main(argv=None):
    ap = _parser()
    args = ap.parse_args(argv)
    if not args.scenario.is_file():
        ap.error(f"no scenario file {args.scenario}")
    if not os.access(args.cli, os.X_OK):
        ap.error(f"no interceptsim binary at {args.cli} (give --cli)")
    if len(args.seeds) < 1 or args.steps < 1 or args.eval_every < 1 or args.eval_episodes < 1:
        ap.error("--seeds, --steps, --eval-every and --eval-episodes must be positive")
    if args.lyapunov_penalty < 0 or not math.isfinite(args.lyapunov_penalty):
        ap.error("--lyapunov-penalty must be a finite number >= 0")
    from .ppo import PPOConfig
    cfg = PPOConfig(total_steps=args.steps)  # the trainings' configuration (only --env-threads differs)
    taken = cfg.steps_taken()
    if taken != args.steps:
        print(f"isim_rl.experiment: --steps {args.steps} rounded up to {taken}: a whole number of rollouts of "
              f"{cfg.num_envs * cfg.rollout_steps} steps (num_envs {cfg.num_envs} x rollout_steps "
              f"{cfg.rollout_steps})", file=sys.stderr)
    runs = args.out / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    arms = INITS + ((PENALISED,) if args.lyapunov_penalty > 0 else ())
    scenarios = {init: args.scenario for init in arms}
    if args.lyapunov_penalty > 0:
        text = args.scenario.read_text()
        if any(line.startswith("rl:") for line in text.splitlines()):
            ap.error(f"{args.scenario} has an rl: section; --lyapunov-penalty writes its own")
        penalised = args.out / f"{args.scenario.stem}_lyapunov_penalty.yaml"
        penalised.write_text(text + f"\nrl:\n  reward: {{lyapunov_penalty: {args.lyapunov_penalty!r}}}\n")
        scenarios[PENALISED] = penalised
    jobs = [(init, seed, runs / f"{init}_{seed}") for init in arms for seed in args.seeds]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for done in concurrent.futures.as_completed(
                [pool.submit(_train, args, init, seed, out, scenarios[init]) for init, seed, out in jobs
                 if not (out / "policy.json").exists()]):
            init, seed = done.result()
            print(f"trained {init} seed {seed}", file=sys.stderr)
    curves = {(init, seed): _curve(out / "curve.csv") for init, seed, out in jobs}
    verification = {"initial": _verify(args.cli, PAPER_POLICY, args.out / "verify_initial")}
    for init, seed, out in jobs:
        verification[f"{init}_{seed}"] = _verify(args.cli, out / "policy.json", out / "verify")
    initial = curves[("lyapunov", args.seeds[0])][0]["success"]
    random_final = sum(curves[("random", s)][-1]["success"] for s in args.seeds) / len(args.seeds)
    rows = []
    for init in arms:
        for seed in args.seeds:
            c = curves[(init, seed)]
            final = c[-1]
            hits = round(final["success"] * args.eval_episodes)
            lo, hi = wilson_interval(hits, args.eval_episodes)
            v = verification[f"{init}_{seed}"]
            rows.append({"init": init, "seed": seed, "start_success": c[0]["success"],
                         "steps_to_initial_level": _first_reaching(c, initial),
                         "steps_to_random_final_level": _first_reaching(c, random_final),
                         "steps_to_0_95": _first_reaching(c, 0.95),
                         "final_success": final["success"], "ci95": [lo, hi], "final_cep_m": final["cep"],
                         "best_success": max(r["success"] for r in c), "steps_taken": final["steps"],
                         "violation_x": v["x"], "violation_y": v["y"]})
    _plot(curves, initial, args.out / "curves.png")
    fmt = lambda s: "not reached" if s is None else f"{s:,}"
    rounded = "" if taken == args.steps else f" (--steps {args.steps:,} rounded up to whole rollouts)"
    lines = [f"Scenario `{args.scenario.name}`, {taken:,} environment steps per training{rounded}, held-out "
             f"campaign of {args.eval_episodes} episodes evaluated every {args.eval_every:,} steps. "
             f"Initial (paper) policy: success {initial:.3f}; random initialisation's final mean "
             f"{random_final:.3f}. Verification of the initial network: violation fraction "
             f"x {verification['initial']['x']:.4f}, y {verification['initial']['y']:.4f}.", "",
             "| init | seed | success at 0 | steps to the initial level | steps to random's final level | "
             "steps to 0.95 | final success (95 % CI) | best success | final CEP (m) | violation x / y after |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['init']} | {r['seed']} | {r['start_success']:.3f} | {fmt(r['steps_to_initial_level'])} | "
                     f"{fmt(r['steps_to_random_final_level'])} | {fmt(r['steps_to_0_95'])} | {r['final_success']:.3f} "
                     f"({r['ci95'][0]:.3f}–{r['ci95'][1]:.3f}) | {r['best_success']:.3f} | {r['final_cep_m']:.3f} | "
                     f"{r['violation_x']:.4f} / {r['violation_y']:.4f} |")
    (args.out / "table.md").write_text("\n".join(lines) + "\n")
    (args.out / "summary.json").write_text(json.dumps(
        {"scenario": str(args.scenario), "lyapunov_penalty": args.lyapunov_penalty, "steps": args.steps,
         "steps_taken": taken, "seeds": args.seeds, "eval_every": args.eval_every,
         "eval_episodes": args.eval_episodes, "initial_success": initial, "random_final_success": random_final,
         "verification": verification, "rows": rows}, indent=1) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
