"""Command line of isim_rl: PPO fine-tuning of the paper's controller, and evaluation.

    build/venv/bin/python -m isim_rl train --scenario S \
        --init lyapunov|random --steps N --seed K --out DIR [--force] [--eval-every M --eval-episodes E]
    build/venv/bin/python -m isim_rl eval --scenario S \
        --policy FILE.json|actor.pt [--episodes E --eval-seed X]

(build/venv: the build tree's venv, cmake/Venv.cmake. Installed by `cmake --install`:
python3 -m isim_rl; installed by pip (learning/rl/pyproject.toml): also the script isim-rl.)

train writes DIR/curve.csv (a row at env step 0 and after every PPO update; the eval_* columns
are filled where an evaluation ran: at step 0, every M environment steps and at the end; empty
otherwise), DIR/actor.pt (actor and critic state, the config, the final evaluation) and
DIR/policy.json (the actor in the policy-file format, flown by `interceptsim fly/batch` with
policy.params.policy_file pointing to it). Every PPOConfig field is an option (--num-envs,
--actor-lr, ...). Bad arguments and missing or invalid files exit with status 2.

DIR must not exist or be empty: train refuses an existing, non-empty one (exit 2) unless
--force, which replaces it. The run is written into DIR.partial-PID beside DIR and renamed to DIR
when complete, so DIR holds one whole run or nothing: a failed run removes its DIR.partial-PID
and leaves an old DIR as it was (a killed one leaves DIR.partial-PID). There is no resume: runs
are not checkpointed (the vector environment's episodes in flight cannot be saved). --steps is
rounded up to a whole number of rollouts (--num-envs x --rollout-steps steps), with a note on
stderr; the outputs record the steps taken (policy.json's training.steps_requested: --steps).
"""
import argparse
import csv
import dataclasses
import json
import math
import os
import pathlib
import shutil
import sys
import textwrap

import interceptsim

DEFAULT_POLICY = pathlib.Path(interceptsim.DATA_DIR) / "policy" / "networks" / "paper_ibvs.json"

CURVE_COLUMNS = ["env_steps", "update", "wall_s", "episodes", "train_return_mean", "train_success_rate",
                 "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "std_mean",
                 "steps_per_s", "eval_success_rate", "eval_ci95_lo", "eval_ci95_hi", "eval_cep_m",
                 "eval_miss_mean_m", "eval_return_mean"]
# With --lyapunov-constraint true, after those (isim_rl.lyapunov_constraint's stats per update).
CONSTRAINT_COLUMNS = [f"{k}_{a}" for a in ("x", "y") for k in (
    "constraint_g", "constraint_budget", "constraint_lambda", "constraint_counterexamples", "sampled_violation")]


class UsageError(Exception):
    pass


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """--help shows every option's default ("(default: X)", argparse's value), except for
    required options and for help texts that state their default themselves. Lines are not
    broken inside a word or at its hyphens (paths stay whole)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.required or "(default" in text:
            return text
        return super()._get_help_string(action)

    def _split_lines(self, text, width):
        return textwrap.wrap(" ".join(text.split()), width, break_on_hyphens=False, break_long_words=False)


def _existing_file(path, what):
    if not os.path.isfile(path):
        raise UsageError(f"{what} not found: {path}")
    return path


CONFIG_OPTIONS_SKIPPED = ("total_steps", "seed", "progress")  # --steps, --seed, --no-progress


def _true_false(s):
    try:
        return {"true": True, "false": False}[s.lower()]
    except KeyError:
        raise argparse.ArgumentTypeError(f"expected true or false, got {s!r}")


def _widths(s):
    return tuple(int(v) for v in s.split(","))


# What the generic options mean (the rest: PPOConfig's field of the name; docs/rl.md).
OPTION_HELP = {
    "critic_warmup_updates": "the first K updates train only the critic, on the initial policy's rollouts",
    "kl_init_coef": "weight of KL(pi || initial policy) in the actor's loss (0: off)",
    "kl_init_anneal_steps": "the KL weight falls linearly to 0 over these environment steps (0: it stays)",
    "target_kl": "stop an update's epochs after the first whose mean approximate KL exceeds this (0: off)",
    "lr_warmup_steps": "the actor's learning rate rises linearly from 0 over its first these steps (0: none)",
    "guard_every": "the guard: every N actor updates the mean policy flies its own campaign and an update that "
                   "loses more than --guard-tolerance of success is rolled back (0: off)",
    "guard_episodes": "episodes of each guard check (environment steps beyond --steps)",
    "guard_tolerance": "how far below the best accepted success a guard check may fall",
    "init_std": "initial action std of the actor's Gaussian, m/s",
    "torch_threads": "PyTorch's intra-op threads while training",
    "lyapunov_constraint": "constrain every update by the method's dataset condition D + eta W <= 0 over each "
                           "axis' RoI, a Lagrange multiplier per axis (isim_rl.lyapunov_constraint)",
    "constraint_budget": "the constraint's budget: this times the initial policy's mean shortfall (1/s)",
    "constraint_states": "fixed uniform RoI states per axis on which the constraint is measured",
    "constraint_batch": "of those states, how many each penalty step uses",
    "constraint_counterexamples": "counterexamples per axis from each refresh (worst of a pool, then gradient ascent)",
    "constraint_refresh_every": "updates between counterexample refreshes",
    "constraint_ascent_steps": "projected sign-gradient ascent steps of each refresh",
    "constraint_dual_lr": "the multipliers' dual ascent step: lambda += this * (g / budget - 1)",
    "constraint_lambda_init": "the multipliers' initial value",
    "constraint_epsilon": "states with |pbar| below this are left out of the constraint (certify's excluded set)",
}


def _config_options(parser):
    """An option per PPOConfig field, its default the field's."""
    from .ppo import PPOConfig
    for f in dataclasses.fields(PPOConfig):
        if f.name in CONFIG_OPTIONS_SKIPPED:
            continue
        opt = "--" + f.name.replace("_", "-")
        if f.type in (bool, "bool"):
            parser.add_argument(opt, type=_true_false, default=f.default, metavar="true|false",
                                help=f"PPOConfig.{f.name}")
        elif f.name == "critic_hidden":
            parser.add_argument(opt, type=_widths, default=f.default, metavar="W,W",
                                help=f"critic hidden widths (default: {','.join(map(str, f.default))})")
        elif f.name == "env_threads":
            parser.add_argument(opt, type=int, default=f.default,
                                help="C++ worker threads of the training and evaluation environments "
                                     "(default: min(their number of environments, CPUs))")
        elif f.name == "backend":
            parser.add_argument(opt, choices=("auto", "native", "torch"), default=f.default,
                                help="the networks' arithmetic: native (C++ kernels), torch, or auto (native "
                                     "where built); the same algorithm and random numbers")
        elif f.name == "action_space":
            parser.add_argument(opt, choices=("normalized", "physical"), default=f.default,
                                help="the environments' action space: normalized ([-1, 1] mapped to the "
                                     "physical limits) or physical (m/s); the same learning either way")
        elif f.name == "constraint_problem":
            parser.add_argument(opt, default=f.default, metavar="POLICY.json",
                                help="with --lyapunov-constraint: the policy file whose problem section defines D, "
                                     "W, eta and the RoI (default: --policy-file)")
        elif f.name == "update_threads":
            parser.add_argument(opt, type=int, choices=(1, 2), default=f.default,
                                help="native backend: threads of the learning update, the same numbers on 1 or 2 "
                                     "(default: 2 with 2 CPUs or more)")
        else:
            kind = int if f.type in (int, "int") else float
            parser.add_argument(opt, type=kind, default=f.default, help=OPTION_HELP.get(f.name, f"PPOConfig.{f.name}"))


def _parser():
    from .evaluate import EVAL_SEED
    from .ppo import SEED_STRIDE
    p = argparse.ArgumentParser(prog="python3 -m isim_rl", description=__doc__.split("\n")[0],
                                formatter_class=HelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="PPO on a scenario's VectorInterceptEnv", formatter_class=HelpFormatter,
                       description="PPO fine-tuning on a scenario's VectorInterceptEnv; writes DIR/curve.csv, "
                                   "DIR/actor.pt and DIR/policy.json.")
    t.add_argument("--scenario", required=True, help="scenario YAML file")
    t.add_argument("--init", required=True, choices=["lyapunov", "random"],
                   help="lyapunov: the policy file's weights; random: same architecture, PyTorch init")
    t.add_argument("--steps", required=True, type=int,
                   help="environment steps (all environments together), rounded up to whole rollouts "
                        "of --num-envs x --rollout-steps steps")
    t.add_argument("--seed", required=True, type=int,
                   help=f"torch seed; environment i's reset seed: seed * {SEED_STRIDE} + i")
    t.add_argument("--out", required=True, metavar="DIR",
                   help="output directory: must not exist or be empty (unless --force); appears when the run is "
                        "complete (written as DIR.partial-PID, then renamed)")
    t.add_argument("--force", action="store_true",
                   help="replace an existing DIR: its old contents are removed when the new run is complete")
    t.add_argument("--policy-file", default=str(DEFAULT_POLICY),
                   help="initial weights (lyapunov), architecture and export template")
    t.add_argument("--eval-every", type=int, default=0, help="evaluate every M env steps (0: start and end only)")
    t.add_argument("--eval-episodes", type=int, default=100, help="episodes of each held-out evaluation")
    t.add_argument("--eval-seed", type=int, default=EVAL_SEED, help="held-out campaign seed (evaluate.EVAL_SEED)")
    t.add_argument("--no-progress", action="store_true", help="no status line on stderr")
    _config_options(t)
    e = sub.add_parser("eval", help="deterministic evaluation of a policy.json or actor.pt",
                       formatter_class=HelpFormatter,
                       description="Deterministic evaluation (the actor's mean action) on a held-out campaign; "
                                   "prints a JSON object.")
    e.add_argument("--scenario", required=True, help="scenario YAML file")
    e.add_argument("--policy", required=True, help="a policy JSON file or a train run's actor.pt")
    e.add_argument("--episodes", type=int, default=100, help="episodes of the held-out campaign")
    e.add_argument("--eval-seed", type=int, default=EVAL_SEED, help="held-out campaign seed (evaluate.EVAL_SEED)")
    return p


def _clamps(scenario):
    from .actor import C_Z_RANGE, V_Z_RANGE
    from .ppo import scenario_settings
    clamps, _ = scenario_settings(scenario)
    return clamps if clamps is not None else (V_Z_RANGE, C_Z_RANGE)


def _load_actor(path, scenario):
    import torch
    from .actor import PaperActor, from_policy_json
    vz, cz = _clamps(scenario)
    if path.endswith(".pt"):
        saved = torch.load(path)
        actor = from_policy_json(saved["policy_file"], v_z_range=vz, c_z_range=cz)
        actor.load_state_dict(saved["actor"])
        return actor
    return from_policy_json(path, v_z_range=vz, c_z_range=cz)


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return str(v)


def config_from_args(args):
    """The PPOConfig of parsed train arguments (not validated)."""
    from .ppo import PPOConfig
    config = {f.name: getattr(args, f.name) for f in dataclasses.fields(PPOConfig)
              if f.name not in CONFIG_OPTIONS_SKIPPED}
    return PPOConfig(total_steps=args.steps, seed=args.seed, progress=not args.no_progress, **config)


def _inside(path, directory):
    """Whether `path` is `directory` or inside it (real paths)."""
    path, directory = os.path.realpath(path), os.path.realpath(directory)
    return os.path.commonpath([path, directory]) == directory


def _check_out(args):
    """The real path of --out, refusing (UsageError) an existing non-empty one unless --force,
    and with --force one that holds the run's own inputs or the working directory."""
    out = pathlib.Path(os.path.realpath(args.out))
    if not out.exists():
        return out
    if not out.is_dir():
        raise UsageError(f"--out {args.out} exists and is not a directory")
    if _inside(os.getcwd(), out):
        raise UsageError(f"--out {args.out} is the working directory or holds it; give another --out")
    if any(out.iterdir()):
        if not args.force:
            raise UsageError(f"--out {args.out} exists and is not empty (a previous run?): give another --out, "
                             f"or --force to replace it (its contents are removed when the new run is complete)")
        for what, path in (("--scenario", args.scenario), ("--policy-file", args.policy_file)):
            if _inside(path, out):
                raise UsageError(f"--force would remove {what} {path}: it is inside --out {args.out}")
    return out


def _publish(partial, out, args):
    """Renames the complete run `partial` to `out`: onto a missing or empty `out`, or with
    --force in place of a non-empty one (renamed aside, then removed)."""
    if out.is_dir() and any(out.iterdir()):
        if not args.force:  # it appeared during the run
            raise UsageError(f"--out {args.out} was filled by something else during the run; this run is in "
                             f"{partial}")
        old = out.with_name(f"{out.name}.old-{os.getpid()}")
        os.rename(out, old)
        os.rename(partial, out)
        shutil.rmtree(old)
    else:
        os.rename(partial, out)  # replaces an empty directory


def cmd_train(args):
    import torch
    from . import actor as actor_mod
    from .evaluate import Evaluator
    from .ppo import train

    _existing_file(args.scenario, "scenario")
    _existing_file(args.policy_file, "policy file")
    if args.steps < 1 or args.seed < 0 or args.eval_every < 0 or args.eval_episodes < 1:
        raise UsageError("--steps and --eval-episodes must be >= 1, --seed and --eval-every >= 0")
    cfg = config_from_args(args)
    if cfg.lyapunov_constraint and cfg.constraint_problem is None:
        cfg.constraint_problem = os.path.abspath(args.policy_file)
    try:
        cfg.validate()
    except ValueError as e:
        raise UsageError(str(e))
    out = _check_out(args)
    vz, cz = _clamps(args.scenario)
    lyap = actor_mod.from_policy_json(args.policy_file, math.log(cfg.init_std), vz, cz)
    actor = lyap if args.init == "lyapunov" else actor_mod.random_init(lyap, args.seed)
    total = cfg.steps_taken()
    if total != args.steps:
        print(f"isim_rl: --steps {args.steps} rounded up to {total}: a whole number of rollouts of "
              f"{cfg.num_envs * cfg.rollout_steps} steps (--num-envs {cfg.num_envs} x --rollout-steps "
              f"{cfg.rollout_steps})", file=sys.stderr)
        cfg.total_steps = total  # what the outputs record: the steps taken

    partial = out.with_name(f"{out.name}.partial-{os.getpid()}")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        partial.mkdir()
    except OSError as e:
        raise UsageError(f"--out {args.out}: cannot create {partial}: {e.strerror}")
    keep = False  # the partial folder: removed unless renamed to out, or kept when out was taken meanwhile
    try:
        state = {"next_eval": args.eval_every, "last": None}
        evaluator = Evaluator(args.scenario, args.eval_episodes, args.eval_seed, threads=cfg.env_threads)
        curve = open(partial / "curve.csv", "w", newline="")
        columns = CURVE_COLUMNS + (CONSTRAINT_COLUMNS if cfg.lyapunov_constraint else [])
        writer = csv.DictWriter(curve, fieldnames=columns)
        writer.writeheader()

        def row(stats, ev):
            r = {k: stats.get(k) for k in columns}
            if ev is not None:
                for k in ("success_rate", "ci95_lo", "ci95_hi", "cep_m", "miss_mean_m", "return_mean"):
                    r["eval_" + k] = ev[k]
                state["last"] = ev
            writer.writerow({k: _fmt(v) for k, v in r.items()})
            curve.flush()

        def on_update(stats):
            ev = None
            if stats["env_steps"] >= total or (args.eval_every and stats["env_steps"] >= state["next_eval"]):
                ev = evaluator(actor)
                while args.eval_every and state["next_eval"] <= stats["env_steps"]:
                    state["next_eval"] += args.eval_every
            row(stats, ev)

        try:
            row({"env_steps": 0, "update": 0, "wall_s": 0.0, "episodes": 0}, evaluator(actor))
            actor_out, critic, history = train(args.scenario, actor, cfg, on_update=on_update)
        finally:
            curve.close()
            evaluator.close()
        note = {"init": args.init, "initial_policy_file": os.path.abspath(args.policy_file),
                "scenario": os.path.abspath(args.scenario), "env_steps": history[-1]["env_steps"],
                "steps_requested": args.steps, "seed": args.seed, "ppo_config": dataclasses.asdict(cfg),
                "log_std": actor_out.log_std.detach().tolist(), "final_eval": state["last"],
                "guard_env_steps": history[-1].get("guard_env_steps", 0),
                "guard_rejections": history[-1].get("guard_rejections", 0)}
        torch.save({"actor": actor_out.state_dict(), "critic": critic.state_dict(), "policy_file":
                    os.path.abspath(args.policy_file), "config": dataclasses.asdict(cfg), "init": args.init,
                    "steps_requested": args.steps, "final_eval": state["last"]}, partial / "actor.pt")
        actor_mod.to_policy_json(actor_out, args.policy_file, partial / "policy.json", training=note)
        try:
            _publish(partial, out, args)
        except UsageError:
            keep = True  # the finished run stays where it is (the message names it)
            raise
        keep = True
    finally:
        if not keep:
            shutil.rmtree(partial, ignore_errors=True)
    print(json.dumps({"out": str(pathlib.Path(args.out)), "final_eval": state["last"],
                      "env_steps": history[-1]["env_steps"], "steps_per_s": history[-1]["steps_per_s"]}))
    return 0


def cmd_eval(args):
    from .evaluate import evaluate
    _existing_file(args.scenario, "scenario")
    _existing_file(args.policy, "policy")
    if args.episodes < 1:
        raise UsageError("--episodes must be >= 1")
    actor = _load_actor(args.policy, args.scenario)
    print(json.dumps(evaluate(actor, args.scenario, args.episodes, args.eval_seed)))
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)  # exits 2 on bad usage
    import interceptsim
    try:
        return {"train": cmd_train, "eval": cmd_eval}[args.command](args)
    except (UsageError, interceptsim.InputError, FileNotFoundError) as e:
        print(f"isim_rl: error: {e}", file=sys.stderr)
        return 2
    except ValueError as e:  # a bad policy file or config value
        print(f"isim_rl: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
