"""Command line of isim_rl: PPO fine-tuning of the paper's controller, and evaluation.

    build/venv/bin/python -m isim_rl train --scenario S \
        --init lyapunov|random --steps N --seed K --out DIR [--eval-every M --eval-episodes E]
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
"""
import argparse
import csv
import dataclasses
import json
import math
import os
import pathlib
import sys

import interceptsim

DEFAULT_POLICY = pathlib.Path(interceptsim.DATA_DIR) / "policy" / "networks" / "paper_ibvs.json"

CURVE_COLUMNS = ["env_steps", "update", "wall_s", "episodes", "train_return_mean", "train_success_rate",
                 "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction", "std_mean",
                 "steps_per_s", "eval_success_rate", "eval_ci95_lo", "eval_ci95_hi", "eval_cep_m",
                 "eval_miss_mean_m", "eval_return_mean"]


class UsageError(Exception):
    pass


def _existing_file(path, what):
    if not os.path.isfile(path):
        raise UsageError(f"{what} not found: {path}")
    return path


def _config_options(parser):
    from .ppo import PPOConfig
    for f in dataclasses.fields(PPOConfig):
        if f.name in ("total_steps", "seed", "progress"):
            continue  # --steps, --seed, --no-progress
        opt = "--" + f.name.replace("_", "-")
        if f.type in (bool, "bool"):
            parser.add_argument(opt, type=lambda s: {"true": True, "false": False}[s.lower()], default=None,
                                metavar="true|false", help=f"PPOConfig.{f.name} (default {f.default})")
        elif f.name == "critic_hidden":
            parser.add_argument(opt, type=lambda s: tuple(int(v) for v in s.split(",")), default=None,
                                metavar="W,W", help=f"critic hidden widths (default {','.join(map(str, f.default))})")
        else:
            kind = int if f.type in (int, "int") or f.name == "env_threads" else float
            parser.add_argument(opt, type=kind, default=None, help=f"PPOConfig.{f.name} (default {f.default})")


def _parser():
    p = argparse.ArgumentParser(prog="python3 -m isim_rl", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="PPO on a scenario's VectorInterceptEnv")
    t.add_argument("--scenario", required=True)
    t.add_argument("--init", required=True, choices=["lyapunov", "random"],
                   help="lyapunov: the policy file's weights; random: same architecture, PyTorch init")
    t.add_argument("--steps", required=True, type=int, help="environment steps")
    t.add_argument("--seed", required=True, type=int)
    t.add_argument("--out", required=True, help="output directory (created)")
    t.add_argument("--policy-file", default=str(DEFAULT_POLICY),
                   help="initial weights (lyapunov), architecture and export template")
    t.add_argument("--eval-every", type=int, default=0, help="evaluate every M env steps (0: start and end only)")
    t.add_argument("--eval-episodes", type=int, default=100)
    t.add_argument("--eval-seed", type=int, default=None, help="held-out campaign seed (evaluate.EVAL_SEED)")
    t.add_argument("--no-progress", action="store_true", help="no status line on stderr")
    _config_options(t)
    e = sub.add_parser("eval", help="deterministic evaluation of a policy.json or actor.pt")
    e.add_argument("--scenario", required=True)
    e.add_argument("--policy", required=True, help="a policy JSON file or a train run's actor.pt")
    e.add_argument("--episodes", type=int, default=100)
    e.add_argument("--eval-seed", type=int, default=None)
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


def cmd_train(args):
    import torch
    from . import actor as actor_mod
    from .evaluate import EVAL_SEED, Evaluator
    from .ppo import PPOConfig, train

    _existing_file(args.scenario, "scenario")
    _existing_file(args.policy_file, "policy file")
    if args.steps < 1 or args.seed < 0 or args.eval_every < 0 or args.eval_episodes < 1:
        raise UsageError("--steps and --eval-episodes must be >= 1, --seed and --eval-every >= 0")
    overrides = {f.name: getattr(args, f.name) for f in dataclasses.fields(PPOConfig)
                 if f.name not in ("total_steps", "seed", "progress") and getattr(args, f.name, None) is not None}
    cfg = PPOConfig(total_steps=args.steps, seed=args.seed, progress=not args.no_progress, **overrides)
    try:
        cfg.validate()
    except ValueError as e:
        raise UsageError(str(e))
    vz, cz = _clamps(args.scenario)
    lyap = actor_mod.from_policy_json(args.policy_file, math.log(cfg.init_std), vz, cz)
    actor = lyap if args.init == "lyapunov" else actor_mod.random_init(lyap, args.seed)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    evaluator = Evaluator(args.scenario, args.eval_episodes, EVAL_SEED if args.eval_seed is None else args.eval_seed,
                          threads=cfg.env_threads)
    state = {"next_eval": args.eval_every, "last": None}
    curve = open(out / "curve.csv", "w", newline="")
    writer = csv.DictWriter(curve, fieldnames=CURVE_COLUMNS)
    writer.writeheader()

    def row(stats, ev):
        r = {k: stats.get(k) for k in CURVE_COLUMNS}
        if ev is not None:
            for k in ("success_rate", "ci95_lo", "ci95_hi", "cep_m", "miss_mean_m", "return_mean"):
                r["eval_" + k] = ev[k]
            state["last"] = ev
        writer.writerow({k: _fmt(v) for k, v in r.items()})
        curve.flush()

    total = math.ceil(cfg.total_steps / (cfg.num_envs * cfg.rollout_steps)) * cfg.num_envs * cfg.rollout_steps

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
            "seed": args.seed, "ppo_config": dataclasses.asdict(cfg),
            "log_std": actor_out.log_std.detach().tolist(), "final_eval": state["last"]}
    torch.save({"actor": actor_out.state_dict(), "critic": critic.state_dict(), "policy_file":
                os.path.abspath(args.policy_file), "config": dataclasses.asdict(cfg), "init": args.init,
                "final_eval": state["last"]}, out / "actor.pt")
    actor_mod.to_policy_json(actor_out, args.policy_file, out / "policy.json", training=note)
    print(json.dumps({"out": str(out), "final_eval": state["last"], "env_steps": history[-1]["env_steps"],
                      "steps_per_s": history[-1]["steps_per_s"]}))
    return 0


def cmd_eval(args):
    from .evaluate import EVAL_SEED, evaluate
    _existing_file(args.scenario, "scenario")
    _existing_file(args.policy, "policy")
    if args.episodes < 1:
        raise UsageError("--episodes must be >= 1")
    actor = _load_actor(args.policy, args.scenario)
    print(json.dumps(evaluate(actor, args.scenario, args.episodes,
                              EVAL_SEED if args.eval_seed is None else args.eval_seed)))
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
