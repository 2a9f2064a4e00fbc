"""The experiment of the paper's next step: PPO fine-tuning from the Lyapunov initialisation
against a random initialisation, same budget, several seeds, on one scenario; ablations of what
keeps the initial policy's level; learning curves, a table, and the re-verification of every
fine-tuned network.

    build/venv/bin/python -m isim_rl.experiment --scenario scenarios/moving_target.yaml \\
        --seeds 1 2 3 4 5 --ablation-seeds 1 2 3 --steps 200000 --lyapunov-penalty 0.05 --out docs/rl_experiment

Arms (ARMS; --arms chooses some): `lyapunov`, `random` and `lyapunov_penalised` train with the
settings of the experiment's first version (CURRENT: no critic warm-up, no KL penalty, initial
std 0.5 m/s, no target KL, no learning-rate warm-up), from the paper network, from a random
network, and from the paper network with the Lyapunov reward term (rl.reward.lyapunov_penalty =
--lyapunov-penalty; the arm needs it > 0). The ablation arms each change one CURRENT setting:
`critic_warmup`, `kl_init`, `small_std`, `target_kl`, `lr_warmup`, and `all_five` all five
together. `keep_start` trains with the trainer's defaults (no options: PPOConfig's, which are
CURRENT with the guard on, `--guard-every 1`) and is the recommended arm (RECOMMENDED,
summary.json's recommended_arm); `guard_critic_warmup` adds a 10-update critic warm-up to it.
`constrained` is keep_start with the Lyapunov constraint (--lyapunov-constraint true:
isim_rl.lyapunov_constraint, the method's dataset condition over each axis' RoI kept by Lagrange
multipliers, budget 0.25 of the start's shortfall); `constrained_budget_1` and
`constrained_budget_0_5` loosen its budget to 1 and 0.5 (the first ablation seed only: the
trade-off as the constraint tightens). `lyapunov` and `keep_start` train with --seeds, the
others with --ablation-seeds.

Each training is `python3 -m isim_rl train` (its own process, --jobs at a time), evaluated on the
same held-out campaign every --eval-every steps; then `interceptsim verify` runs on the initial
network and on every fine-tuned one, and `interceptsim certify` on the initial network and on those
of CERTIFY_ARMS (lyapunov, lyapunov_penalised, keep_start and the constrained ones): table.md's
"before and after" section and the constrained arm against its goal (summary.json: certified,
constrained_goal). Writes OUT/runs/<arm>_<seed>/ (curve.csv, actor.pt, policy.json, verify/,
certify/), OUT/curves.png, OUT/table.md and OUT/summary.json. Run again on the same
OUT, it keeps every training whose policy.json exists and starts the others over (train --force).
--steps is rounded up to whole rollouts as train rounds it (summary.json: steps, steps_taken).

Curve metrics (isim_rl.curve_metrics): the steps from which the held-out success stays at or
above 0.95 and at or above the initial level, the worst success after the start (the dip) and
its steps, the area under the success curve (its mean level), and the first touch of 0.95
(labelled so: it may fall back). The selection rule the table states, over the arms of several
seeds (not the one-seed budget sweep): an arm qualifies when no evaluation of any seed falls
below the initial policy's lower Wilson bound; of those, the one whose slowest seed stays at 0.95
earliest (then the higher mean area) is the measured best, which the recommended arm should be.
"""
import argparse
import concurrent.futures
import csv
import hashlib
import json
import math
import os
import pathlib
import subprocess
import sys

from .__main__ import HelpFormatter
from . import curve_metrics
from .evaluate import wilson_interval

import interceptsim

SOURCE = pathlib.Path(interceptsim.DATA_DIR)
PAPER_POLICY = SOURCE / "policy" / "networks" / "paper_ibvs.json"
PENALISED = "lyapunov_penalised"  # the Lyapunov start, trained with the Lyapunov reward term
# The settings of the experiment's first version, spelled out so that they stay whatever the
# trainer's defaults become.
CURRENT = {"critic-warmup-updates": "0", "kl-init-coef": "0", "kl-init-anneal-steps": "0", "init-std": "0.5",
           "target-kl": "0", "lr-warmup-steps": "0", "guard-every": "0"}
FIVE = {"critic-warmup-updates": "10", "kl-init-coef": "1", "kl-init-anneal-steps": "100000", "init-std": "0.2",
        "target-kl": "0.01", "lr-warmup-steps": "30000"}
RECOMMENDED = "keep_start"
CONSTRAINED = "constrained"  # the trainer's defaults with the Lyapunov constraint (isim_rl.lyapunov_constraint)
# arm: (init, train options, seeds: "main" (--seeds), "ablation" (--ablation-seeds) or "sweep" (the
# first of --ablation-seeds)).
ARMS = {
    "lyapunov": ("lyapunov", CURRENT, "main"),
    "random": ("random", CURRENT, "ablation"),
    PENALISED: ("lyapunov", CURRENT, "ablation"),
    "critic_warmup": ("lyapunov", {**CURRENT, "critic-warmup-updates": "10"}, "ablation"),
    "kl_init": ("lyapunov", {**CURRENT, "kl-init-coef": "1", "kl-init-anneal-steps": "100000"}, "ablation"),
    "small_std": ("lyapunov", {**CURRENT, "init-std": "0.2"}, "ablation"),
    "target_kl": ("lyapunov", {**CURRENT, "target-kl": "0.01"}, "ablation"),
    "lr_warmup": ("lyapunov", {**CURRENT, "lr-warmup-steps": "30000"}, "ablation"),
    "all_five": ("lyapunov", {**CURRENT, **FIVE}, "ablation"),
    "guard_critic_warmup": ("lyapunov", {"critic-warmup-updates": "10"}, "ablation"),
    RECOMMENDED: ("lyapunov", {}, "main"),
    CONSTRAINED: ("lyapunov", {"lyapunov-constraint": "true"}, "ablation"),
    # The constraint loosened (budget 1: no worse than the start; 0.5), first ablation seed only.
    "constrained_budget_1": ("lyapunov", {"lyapunov-constraint": "true", "constraint-budget": "1"}, "sweep"),
    "constrained_budget_0_5": ("lyapunov", {"lyapunov-constraint": "true", "constraint-budget": "0.5"}, "sweep"),
}
# The arms whose every network `interceptsim certify` proves (and the initial network).
CERTIFY_ARMS = ("lyapunov", PENALISED, RECOMMENDED, CONSTRAINED, "constrained_budget_1", "constrained_budget_0_5")


def _train(args, arm, seed, out, scenario):
    init, options, _ = ARMS[arm]
    cmd = [sys.executable, "-m", "isim_rl", "train", "--scenario", str(scenario), "--init", init,
           "--steps", str(args.steps), "--seed", str(seed), "--out", str(out), "--eval-every",
           str(args.eval_every), "--eval-episodes", str(args.eval_episodes), "--no-progress",
           "--env-threads", "1", "--force"]  # out has no policy.json: an unfinished run, started over
    for k, v in options.items():
        cmd += [f"--{k}", v]
    with open(out.parent / f"{out.name}.log", "w") as log:
        subprocess.run(cmd, check=True, stdout=log, stderr=subprocess.STDOUT,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    return arm, seed


def _verify(cli, policy, out):
    subprocess.run([cli, "verify", str(policy), "--out", str(out), "--no-plots", "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    v = json.loads((out / "verify.json").read_text())["full_roi"]
    return {"x": v["x"]["violation_fraction"], "y": v["y"]["violation_fraction"]}


def _certify(cli, policy, out, time_limit, max_depth):
    """certify's fractions per axis ({axis: {safe, violating, undecided}}). certify.json is kept with
    the digest of the policy it certified and the settings (policy.sha256): an existing one of the
    same policy and settings is reused; the boxes and map CSVs (tens of MB) are removed."""
    result, digest_file = out / "certify.json", out / "policy.sha256"
    digest = hashlib.sha256(policy.read_bytes() + f" {time_limit} {max_depth}".encode()).hexdigest()
    if not (result.exists() and digest_file.exists() and digest_file.read_text().strip() == digest):
        depth = ["--max-depth", str(max_depth)] if max_depth else []
        subprocess.run([cli, "certify", str(policy), "--out", str(out), "--no-plots", "--jobs", "1",
                        "--time-limit", str(time_limit), *depth], check=True, stdout=subprocess.DEVNULL)
        for f in out.glob("*.csv"):
            f.unlink()
        digest_file.write_text(digest + "\n")
    axes = json.loads(result.read_text())["axes"]
    return {a: {k: axes[a][f"{k}_fraction"] for k in ("safe", "violating", "undecided")} for a in ("x", "y")}


def _curve(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["eval_success_rate"]:
                rows.append({"steps": int(r["env_steps"]), "success": float(r["eval_success_rate"]),
                             "cep": float(r["eval_cep_m"]), "ret": float(r["eval_return_mean"])})
    return rows


def _plot(curves, arms, initial, band, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = 3
    rows = math.ceil(len(arms) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(14, 3.2 * rows), sharex=True, sharey=True, squeeze=False)
    for ax, arm in zip(axes.flat, arms):
        ax.axhspan(band[0], band[1], color="0.85", label="initial policy, 95 % Wilson")
        ax.axhline(initial, color="k", ls="--", lw=0.8)
        ax.axhline(0.95, color="tab:green", ls=":", lw=0.8, label="0.95")
        for (a, seed), c in sorted(curves.items()):
            if a == arm:
                ax.plot([r["steps"] for r in c], [r["success"] for r in c], lw=1.1, alpha=0.85, label=f"seed {seed}")
        ax.set_title(arm + (" (recommended)" if arm == RECOMMENDED else ""), fontsize=10)
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=7, ncol=2)
    for ax in axes.flat[len(arms):]:
        ax.set_visible(False)
    for ax in axes.flat:
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x / 1000:.0f}k"))
    for ax in axes[-1]:
        ax.set_xlabel("environment steps")
    for ax in axes[:, 0]:
        ax.set_ylabel("held-out success")
    fig.suptitle("Held-out success during PPO fine-tuning, per arm (each line one seed; grey: the initial "
                 "policy's 95 % Wilson band)")
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def _best_arm(rows, arms, floor):
    """The selection rule: arms whose every evaluation of every seed is >= floor; of those the one
    whose slowest seed stays at 0.95 earliest, then the higher mean area. None if none qualifies."""
    scored = []
    for arm in arms:
        r = [x for x in rows if x["arm"] == arm]
        if not r or any(x["worst_success"] is not None and x["worst_success"] < floor for x in r):
            continue
        stays = [x["steps_stay_0_95"] for x in r]
        if any(v is None for v in stays):
            continue
        scored.append((max(stays), -sum(x["auc"] for x in r) / len(r), arm))
    return min(scored)[2] if scored else None


def _parser():
    ap = argparse.ArgumentParser(prog="python3 -m isim_rl.experiment", description=__doc__.split("\n\n")[0],
                                 formatter_class=HelpFormatter)
    ap.add_argument("--scenario", required=True, type=pathlib.Path, help="scenario YAML file")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5],
                    help="training seeds of the lyapunov and the recommended arm")
    ap.add_argument("--ablation-seeds", type=int, nargs="+", default=[1, 2, 3],
                    help="training seeds of the other arms (random, lyapunov_penalised, the ablations)")
    ap.add_argument("--arms", nargs="+", choices=list(ARMS), default=list(ARMS),
                    help="the arms to train and report (lyapunov_penalised needs --lyapunov-penalty > 0)")
    ap.add_argument("--steps", type=int, default=150000,
                    help="environment steps per training (isim_rl train --steps: rounded up to whole rollouts)")
    ap.add_argument("--eval-every", type=int, default=10000, help="held-out evaluation every M environment steps")
    ap.add_argument("--eval-episodes", type=int, default=200, help="episodes of each held-out evaluation")
    ap.add_argument("--jobs", type=int, default=2, help="trainings at a time")
    ap.add_argument("--lyapunov-penalty", type=float, default=0.0,
                    help="> 0: the lyapunov_penalised arm, the Lyapunov start trained with rl.reward.lyapunov_penalty "
                         "set to this (per tick where D + eta W > 0); 0 leaves that arm out")
    ap.add_argument("--certify-time-limit", type=float, default=120,
                    help="interceptsim certify --time-limit (s per axis) for the initial network and those of the "
                         "arms " + ", ".join(CERTIFY_ARMS))
    ap.add_argument("--certify-max-depth", type=int, default=0,
                    help="interceptsim certify --max-depth (0: certify's own default)")
    ap.add_argument("--cli", default=str(SOURCE / "build" / "bin" / "interceptsim"), help="interceptsim binary")
    ap.add_argument("--out", required=True, type=pathlib.Path,
                    help="output directory; trainings whose OUT/runs/<arm>_<seed>/policy.json exists are kept")
    return ap


def _row(arm, seed, c, initial, floor, eval_episodes, v, policy):
    final = c[-1]
    training = json.loads(policy.read_text()).get("training", {})
    lo, hi = wilson_interval(round(final["success"] * eval_episodes), eval_episodes)
    worst, worst_step = curve_metrics.dip(c)
    return {"arm": arm, "init": ARMS[arm][0], "seed": seed, "start_success": c[0]["success"],
            "steps_stay_0_95": curve_metrics.stays_from(c, 0.95),
            "steps_stay_initial": curve_metrics.stays_from(c, initial),
            "first_touch_0_95": curve_metrics.first_touch(c, 0.95),
            "worst_success": worst, "worst_step": worst_step,
            "below_initial_lower_bound": worst is not None and worst < floor,
            "auc": curve_metrics.auc(c), "final_success": final["success"], "ci95": [lo, hi],
            "final_cep_m": final["cep"], "best_success": max(r["success"] for r in c), "steps_taken": final["steps"],
            "violation_x": v["x"], "violation_y": v["y"],
            "guard_env_steps": training.get("guard_env_steps", 0), "guard_rejections": training.get("guard_rejections", 0)}


def _goal(rows, verification, certified):
    """The constrained arm against the issue's goal: held-out success >= 0.95 on every seed, certified
    safe fraction >= the initial network's on both axes and sampled (verify's full-RoI) violation <= it."""
    r = [x for x in rows if x["arm"] == CONSTRAINED]
    if not r:
        return None
    names = [f"{CONSTRAINED}_{x['seed']}" for x in r]
    return {"success_ge_0_95_every_seed": all(x["final_success"] >= 0.95 for x in r),
            "safe_ge_initial_both_axes": all(certified[n][a]["safe"] >= certified["initial"][a]["safe"]
                                             for n in names for a in ("x", "y")),
            "violation_le_initial_both_axes": all(verification[n][a] <= verification["initial"][a]
                                                  for n in names for a in ("x", "y"))}


def _before_after(rows, arms, curves, verification, certified, eval_episodes):
    """table.md's section: per certified arm, before (the initial network) and after (each seed):
    held-out success with its Wilson interval, CEP, verify's sampled violation, certify's fractions."""
    from .evaluate import wilson_interval
    pct = lambda v: f"{100 * v:.3f} %"
    start = next(c[0] for (arm, _), c in curves.items() if ARMS[arm][0] == "lyapunov")
    lo, hi = wilson_interval(round(start["success"] * eval_episodes), eval_episodes)

    def line(name, success, ci, cep, v, c):
        return (f"| {name} | {success:.3f} ({ci[0]:.3f}–{ci[1]:.3f}) | {cep:.3f} | {100 * v['x']:.3f} / "
                f"{100 * v['y']:.3f} % | {pct(c['x']['safe'])} / {pct(c['y']['safe'])} | "
                f"{pct(c['x']['violating'])} / {pct(c['y']['violating'])} | "
                f"{pct(c['x']['undecided'])} / {pct(c['y']['undecided'])} |")
    out = ["", "Before and after, certified (`interceptsim certify`, its defaults) and sampled (`verify`'s full-RoI "
           "grid): x / y per cell.", "",
           "| network | held-out success (95 % CI) | CEP (m) | sampled violation | certified safe | "
           "certified violating | undecided |", "|---|---|---|---|---|---|---|",
           line("initial (paper network)", start["success"], (lo, hi), start["cep"], verification["initial"],
                certified["initial"])]
    for r in rows:
        name = f"{r['arm']}_{r['seed']}"
        if r["arm"] in CERTIFY_ARMS and name in certified:
            out.append(line(f"{r['arm']}, seed {r['seed']}", r["final_success"], r["ci95"], r["final_cep_m"],
                            verification[name], certified[name]))
    goal = _goal(rows, verification, certified)
    if goal is not None:
        words = {"success_ge_0_95_every_seed": "held-out success ≥ 0.95 on every seed",
                 "safe_ge_initial_both_axes": "certified safe fraction ≥ the initial network's on both axes",
                 "violation_le_initial_both_axes": "sampled violation ≤ the initial network's on both axes"}
        out += ["", f"The {CONSTRAINED} arm against the goal: " + "; ".join(
            f"{words[k]}: {'met' if v else 'not met'}" for k, v in goal.items()) + "."]
    return out


def _describe(options):
    """An arm's settings in words: the first version's (CURRENT) or the trainer's defaults, and
    what it changes."""
    if set(CURRENT) <= set(options):
        changed = [f"--{k} {v}" for k, v in options.items() if CURRENT[k] != v]
        return "the first version's settings" + (", " + ", ".join(changed) if changed else "")
    return "the trainer's defaults" + "".join(f", --{k} {v}" for k, v in options.items())


def _arm_summary(rows, arm):
    r = [x for x in rows if x["arm"] == arm]
    stays = [x["steps_stay_0_95"] for x in r]
    return {"seeds": [x["seed"] for x in r], "options": ARMS[arm][1],
            "worst_success_min": min((x["worst_success"] for x in r if x["worst_success"] is not None), default=None),
            "seeds_below_initial_lower_bound": sum(x["below_initial_lower_bound"] for x in r),
            "steps_stay_0_95_max": None if any(v is None for v in stays) else max(stays),
            "auc_mean": sum(x["auc"] for x in r) / len(r),
            "guard_env_steps_mean": sum(x["guard_env_steps"] for x in r) / len(r),
            "final_success_mean": sum(x["final_success"] for x in r) / len(r)}


def main(argv=None):
    ap = _parser()
    args = ap.parse_args(argv)
    if not args.scenario.is_file():
        ap.error(f"no scenario file {args.scenario}")
    if not os.access(args.cli, os.X_OK):
        ap.error(f"no interceptsim binary at {args.cli} (give --cli)")
    if (min(args.seeds + args.ablation_seeds) < 0 or args.steps < 1 or args.eval_every < 1
            or args.eval_episodes < 1):
        ap.error("--seeds and --ablation-seeds must be >= 0; --steps, --eval-every and --eval-episodes positive")
    if args.certify_max_depth < 0 or not (args.certify_time_limit > 0 and math.isfinite(args.certify_time_limit)):
        ap.error("--certify-max-depth must be >= 0 and --certify-time-limit a positive number")
    if args.lyapunov_penalty < 0 or not math.isfinite(args.lyapunov_penalty):
        ap.error("--lyapunov-penalty must be a finite number >= 0")
    arms = [a for a in ARMS if a in args.arms and (a != PENALISED or args.lyapunov_penalty > 0)]
    if PENALISED in args.arms and args.lyapunov_penalty == 0 and "--arms" in (argv or sys.argv):
        ap.error("--arms lyapunov_penalised needs --lyapunov-penalty > 0")
    from .ppo import PPOConfig
    cfg = PPOConfig(total_steps=args.steps)  # the trainings' rollout size (the same in every arm)
    taken = cfg.steps_taken()
    if taken != args.steps:
        print(f"isim_rl.experiment: --steps {args.steps} rounded up to {taken}: a whole number of rollouts of "
              f"{cfg.num_envs * cfg.rollout_steps} steps (num_envs {cfg.num_envs} x rollout_steps "
              f"{cfg.rollout_steps})", file=sys.stderr)
    runs = args.out / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    scenarios = {arm: args.scenario for arm in arms}
    if PENALISED in arms:
        text = args.scenario.read_text()
        if any(line.startswith("rl:") for line in text.splitlines()):
            ap.error(f"{args.scenario} has an rl: section; --lyapunov-penalty writes its own")
        penalised = args.out / f"{args.scenario.stem}_lyapunov_penalty.yaml"
        penalised.write_text(text + f"\nrl:\n  reward: {{lyapunov_penalty: {args.lyapunov_penalty!r}}}\n")
        scenarios[PENALISED] = penalised
    groups = {"main": args.seeds, "ablation": args.ablation_seeds, "sweep": args.ablation_seeds[:1]}
    seeds = {arm: groups[ARMS[arm][2]] for arm in arms}
    jobs = [(arm, seed, runs / f"{arm}_{seed}") for arm in arms for seed in seeds[arm]]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for done in concurrent.futures.as_completed(
                [pool.submit(_train, args, arm, seed, out, scenarios[arm]) for arm, seed, out in jobs
                 if not (out / "policy.json").exists()]):
            arm, seed = done.result()
            print(f"trained {arm} seed {seed}", file=sys.stderr)
    curves = {(arm, seed): _curve(out / "curve.csv") for arm, seed, out in jobs}
    verification = {"initial": _verify(args.cli, PAPER_POLICY, args.out / "verify_initial")}
    for arm, seed, out in jobs:
        verification[f"{arm}_{seed}"] = _verify(args.cli, out / "policy.json", out / "verify")
    certified = {}
    certify_jobs = [("initial", PAPER_POLICY, args.out / "certify_initial")] + [
        (f"{arm}_{seed}", out / "policy.json", out / "certify") for arm, seed, out in jobs if arm in CERTIFY_ARMS]
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {name: pool.submit(_certify, args.cli, policy, out, args.certify_time_limit, args.certify_max_depth)
                   for name, policy, out in certify_jobs}
        certified = {name: f.result() for name, f in futures.items()}
    start = next(c[0] for (arm, _), c in curves.items() if ARMS[arm][0] == "lyapunov")
    initial = start["success"]
    band = wilson_interval(round(initial * args.eval_episodes), args.eval_episodes)
    rows = [_row(arm, seed, curves[(arm, seed)], initial, band[0], args.eval_episodes, verification[f"{arm}_{seed}"],
                 out / "policy.json") for arm, seed, out in jobs]
    # The rule compares arms of several seeds: the one-seed budget sweep is left out of it.
    lyapunov_arms = [a for a in arms if ARMS[a][0] == "lyapunov" and ARMS[a][2] != "sweep"]
    best = _best_arm(rows, lyapunov_arms, band[0])
    _plot(curves, arms, initial, band, args.out / "curves.png")
    fmt = lambda s: "never" if s is None else f"{s:,}"
    rounded = "" if taken == args.steps else f" (--steps {args.steps:,} rounded up to whole rollouts)"
    lines = [f"Scenario `{args.scenario.name}`, {taken:,} environment steps per training{rounded}, held-out "
             f"campaign of {args.eval_episodes} episodes evaluated every {args.eval_every:,} steps. "
             f"Initial (paper) policy: success {initial:.3f} (95 % Wilson {band[0]:.3f}–{band[1]:.3f}). "
             f"Verification of the initial network: violation fraction x {verification['initial']['x']:.4f}, "
             f"y {verification['initial']['y']:.4f}. \"stays\": the steps from which every later evaluation is at "
             f"or above the level; \"worst\": the lowest evaluation after the start; AUC: the mean held-out "
             f"success over the training; \"first touch\": the first evaluation at 0.95 (it may fall back).", "",
             "| arm | seed | stays ≥ 0.95 from | stays ≥ initial from | worst (at step) | AUC | first touch of 0.95 "
             "| final success (95 % CI) | final CEP (m) | violation x / y after |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        worst = "–" if r["worst_success"] is None else (
            f"{r['worst_success']:.3f} ({r['worst_step']:,})" + (" ↓" if r["below_initial_lower_bound"] else ""))
        lines.append(f"| {r['arm']} | {r['seed']} | {fmt(r['steps_stay_0_95'])} | {fmt(r['steps_stay_initial'])} | "
                     f"{worst} | {r['auc']:.3f} | {fmt(r['first_touch_0_95'])} | {r['final_success']:.3f} "
                     f"({r['ci95'][0]:.3f}–{r['ci95'][1]:.3f}) | {r['final_cep_m']:.3f} | "
                     f"{r['violation_x']:.4f} / {r['violation_y']:.4f} |")
    summaries = {arm: _arm_summary(rows, arm) for arm in arms}
    lines += ["", "Per arm (↓: an evaluation below the initial policy's lower Wilson bound "
              f"{band[0]:.3f}):", "",
              "| arm | options | seeds | seeds ever below {:.3f} | worst evaluation | slowest seed stays ≥ 0.95 from "
              "| mean AUC | mean final success | guard's episodes, env steps per training |".format(band[0]),
              "|---|---|---|---|---|---|---|---|---|"]
    for arm in arms:
        a = summaries[arm]
        opts = _describe(ARMS[arm][1])
        worst = "–" if a["worst_success_min"] is None else f"{a['worst_success_min']:.3f}"
        lines.append(f"| {arm} | {opts} | {len(a['seeds'])} | {a['seeds_below_initial_lower_bound']} | {worst} | "
                     f"{fmt(a['steps_stay_0_95_max'])} | {a['auc_mean']:.3f} | {a['final_success_mean']:.3f} | "
                     f"{a['guard_env_steps_mean']:,.0f} |")
    lines += _before_after(rows, arms, curves, verification, certified, args.eval_episodes)
    rule = (f"Selection rule: of the arms from the Lyapunov start (of several seeds) whose every evaluation stays at or above "
            f"{band[0]:.3f}, the one whose slowest seed stays at 0.95 earliest (then the higher mean AUC): "
            f"{best or 'none qualifies'}. The recommended arm (the trainer's defaults): {RECOMMENDED}.")
    lines += ["", rule]
    (args.out / "table.md").write_text("\n".join(lines) + "\n")
    (args.out / "summary.json").write_text(json.dumps(
        {"scenario": str(args.scenario), "lyapunov_penalty": args.lyapunov_penalty, "steps": args.steps,
         "steps_taken": taken, "seeds": args.seeds, "ablation_seeds": args.ablation_seeds,
         "eval_every": args.eval_every, "eval_episodes": args.eval_episodes, "initial_success": initial,
         "initial_ci95": list(band), "recommended_arm": RECOMMENDED, "best_arm_by_rule": best,
         "arms": summaries, "verification": verification, "certified": certified,
         "constrained_goal": _goal(rows, verification, certified), "rows": rows}, indent=1) + "\n")
    print("\n".join(lines))
    if best is not None and RECOMMENDED in arms and best != RECOMMENDED:
        print(f"isim_rl.experiment: note: by the selection rule the best arm is {best}, not {RECOMMENDED}",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
