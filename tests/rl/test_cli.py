"""python3 -m isim_rl: train writes curve.csv, actor.pt, policy.json; bad input exits 2."""
import csv
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import torch

import interceptsim as isim
from isim_rl import actor as A
from isim_rl.__main__ import main

from conftest import PAPER_POLICY
from test_actor import mean, rows


def cli(*args):
    return subprocess.run([sys.executable, "-m", "isim_rl", *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))


def test_train_writes_curve_actor_and_policy(scenario, tmp_path):
    out = tmp_path / "run"
    p = cli("train", "--scenario", scenario, "--init", "lyapunov", "--steps", 1024, "--seed", 2, "--out", out,
            "--eval-every", 512, "--eval-episodes", 4, "--num-envs", 4, "--rollout-steps", 64, "--update-epochs", 2,
            "--env-threads", 1, "--no-progress")
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""  # --no-progress
    with open(out / "curve.csv") as f:
        curve = list(csv.DictReader(f))
    assert [int(r["env_steps"]) for r in curve] == [0, 256, 512, 768, 1024]
    evaluated = [r["env_steps"] for r in curve if r["eval_success_rate"] != ""]
    assert evaluated == ["0", "512", "1024"]
    assert all(0 <= float(r["eval_success_rate"]) <= 1 for r in curve if r["eval_success_rate"])
    assert all(float(r["value_loss"]) >= 0 for r in curve[1:])
    saved = torch.load(out / "actor.pt")
    actor = A.from_policy_json(PAPER_POLICY)
    actor.load_state_dict(saved["actor"])
    r = rows(1000, 4)
    r[:, 2], r[:, 3] = np.clip(r[:, 2], 0.1, 15), np.clip(r[:, 3], 0.5, 50)
    assert np.max(np.abs(np.asarray(isim.PolicyFile(str(out / "policy.json")).command(r)) - mean(actor, r))) <= 1e-12
    doc = json.loads((out / "policy.json").read_text())
    assert doc["training"]["init"] == "lyapunov" and doc["training"]["env_steps"] == 1024
    final = json.loads(p.stdout)["final_eval"]
    assert final["success_rate"] == float(curve[-1]["eval_success_rate"])
    p = cli("eval", "--scenario", scenario, "--policy", out / "policy.json", "--episodes", 4)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["episodes"] == 4


def run_main(args, capsys):
    """main() in this process (no torch import per case): (status, stderr)."""
    try:
        status = main([str(a) for a in args])
    except SystemExit as e:  # argparse's usage errors
        status = e.code
    return status, capsys.readouterr().err


def test_bad_arguments_exit_2(scenario, tmp_path, capsys):
    base = ["train", "--scenario", scenario, "--init", "random", "--steps", 100, "--seed", 1, "--out", tmp_path / "o"]
    cases = [
        (["train", "--scenario", tmp_path / "none.yaml", *base[3:]], "scenario not found"),
        ([*base[:4], "xavier", *base[5:]], "invalid choice"),
        (base[:-2], "--out"),
        ([*base, "--policy-file", tmp_path / "none.json"], "policy file not found"),
        ([*base[:6], -5, *base[7:]], "--steps"),
        ([*base, "--num-envs", 0], "num_envs"),
        ([*base, "--actor-lr", "fast"], "invalid float"),
    ]
    bad_scenario = tmp_path / "bad.yaml"
    bad_scenario.write_text("name: x\npolicy: {type: nonsense}\n")
    cases.append((["train", "--scenario", bad_scenario, *base[3:]], "bad.yaml"))
    bad_policy = tmp_path / "bad.json"
    bad_policy.write_text("[]")
    cases.append(([*base, "--policy-file", bad_policy], "not an InterceptSim policy file"))
    for args, message in cases:
        status, err = run_main(args, capsys)
        assert status == 2, (args, err)
        assert message in err, (args, err)
    assert not (tmp_path / "o").exists()
    p = cli(*cases[0][0])  # and the process's exit status
    assert p.returncode == 2 and "scenario not found" in p.stderr


SMALL = ["--num-envs", 2, "--rollout-steps", 32, "--update-epochs", 1, "--eval-episodes", 2, "--env-threads", 1,
         "--no-progress"]


def snapshot(directory):
    """Every file and folder under `directory`: {relative path: (content or None, mtime_ns)}."""
    return {str(p.relative_to(directory)): (p.read_bytes() if p.is_file() else None, p.stat().st_mtime_ns)
            for p in sorted(directory.rglob("*"))}


def old_run(out):
    """A previous run's folder: an old policy.json and curve.csv, and verify/ as the experiment adds it."""
    (out / "verify").mkdir(parents=True)
    (out / "verify" / "verify.json").write_text('{"old": true}\n')
    (out / "policy.json").write_text('{"old": true}\n')
    (out / "curve.csv").write_text("env_steps\n0\n")
    return snapshot(out)


def test_existing_out_is_refused_and_left_as_it_was(scenario, tmp_path, capsys):
    out = tmp_path / "run"
    before = old_run(out)
    args = ["train", "--scenario", scenario, "--init", "lyapunov", "--steps", 64, "--seed", 1, "--out", out, *SMALL]
    status, err = run_main(args, capsys)
    assert status == 2, err
    assert f"--out {out} exists and is not empty" in err and "--force" in err
    assert snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rl_short.yaml", "run"]  # no run.partial-PID
    p = cli(*args)  # the process's exit status
    assert p.returncode == 2 and f"--out {out} exists and is not empty" in p.stderr
    assert snapshot(out) == before
    # --out a file, and --force over a folder holding the run's own scenario: refused too.
    (tmp_path / "file").write_text("x")
    status, err = run_main([*args[:-len(SMALL) - 2], "--out", tmp_path / "file", *SMALL], capsys)
    assert status == 2 and "is not a directory" in err, err
    inputs = tmp_path / "inputs"
    inputs.mkdir()
    own = inputs / "s.yaml"
    own.write_text(scenario.read_text())
    status, err = run_main(["train", "--scenario", own, *args[3:-len(SMALL) - 2], "--out", inputs, "--force", *SMALL],
                           capsys)
    assert status == 2 and f"--force would remove --scenario {own}" in err, err
    assert own.read_text() == scenario.read_text()


def test_force_replaces_the_old_run_and_steps_are_rounded_up_with_a_note(scenario, tmp_path):
    out = tmp_path / "run"
    old_run(out)
    p = cli("train", "--scenario", scenario, "--init", "lyapunov", "--steps", 100, "--seed", 1, "--out", out,
            "--force", *SMALL)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ("isim_rl: --steps 100 rounded up to 128: a whole number of rollouts of 64 steps "
                        "(--num-envs 2 x --rollout-steps 32)\n")
    assert sorted(os.listdir(out)) == ["actor.pt", "curve.csv", "policy.json"]  # nothing stale
    assert sorted(os.listdir(tmp_path)) == ["rl_short.yaml", "run"]  # no run.partial-PID, run.old-PID
    with open(out / "curve.csv") as f:
        assert [int(r["env_steps"]) for r in csv.DictReader(f)] == [0, 64, 128]
    training = json.loads((out / "policy.json").read_text())["training"]
    assert training["env_steps"] == 128 and training["steps_requested"] == 100
    assert training["ppo_config"]["total_steps"] == 128
    saved = torch.load(out / "actor.pt")
    assert saved["config"]["total_steps"] == 128 and saved["steps_requested"] == 100
    assert json.loads(p.stdout)["env_steps"] == 128


def test_an_empty_out_is_used_and_a_failed_run_leaves_nothing(scenario, tmp_path, monkeypatch, capsys):
    import isim_rl.ppo
    args = ["train", "--scenario", scenario, "--init", "lyapunov", "--steps", 64, "--seed", 1, *SMALL]
    seen = {}

    def failing_train(scenario, actor, config, critic=None, on_update=None):
        partial = [p for p in tmp_path.iterdir() if p.name.startswith("run.partial-")]
        seen["partial"] = [sorted(os.listdir(p)) for p in partial]
        seen["run"] = sorted(os.listdir(tmp_path / "run")) if (tmp_path / "run").exists() else None
        raise RuntimeError("training failed")

    monkeypatch.setattr(isim_rl.ppo, "train", failing_train)
    with pytest.raises(RuntimeError, match="training failed"):
        main([str(a) for a in [*args, "--out", tmp_path / "run"]])
    assert seen == {"partial": [["curve.csv"]], "run": None}  # written beside, not into, --out
    assert sorted(os.listdir(tmp_path)) == ["rl_short.yaml"]  # and removed
    before = old_run(tmp_path / "run")
    with pytest.raises(RuntimeError, match="training failed"):
        main([str(a) for a in [*args, "--out", tmp_path / "run", "--force"]])
    assert seen["partial"] == [["curve.csv"]]
    assert snapshot(tmp_path / "run") == before  # --force replaces only with a complete run
    assert sorted(os.listdir(tmp_path)) == ["rl_short.yaml", "run"]
    monkeypatch.undo()
    (tmp_path / "empty").mkdir()
    status, err = run_main([*args, "--out", tmp_path / "empty"], capsys)
    assert status == 0, err
    assert sorted(os.listdir(tmp_path / "empty")) == ["actor.pt", "curve.csv", "policy.json"]


def help_entries(text):
    """{option: its help text, on one line} from argparse's --help output."""
    entries, current = {}, None
    for line in text.splitlines():
        m = re.match(r"  (--?[\w-]+)", line)
        if m:
            current = m.group(1)
            entries[current] = line[m.end():]
        elif current and line.startswith("   "):
            entries[current] += " " + line
        else:
            current = None
    return {k: " ".join(v.split()) for k, v in entries.items()}


def help_of(run, capsys):
    with pytest.raises(SystemExit) as e:
        run()
    assert e.value.code == 0
    return help_entries(capsys.readouterr().out)


def check_defaults(entries, defaults, required):
    """Every option's help shows its default (argparse's: what the code gets), required ones none."""
    assert set(entries) == {"-h"} | {"--" + d.replace("_", "-") for d in defaults} | set(required)
    for opt, text in entries.items():
        if opt == "-h":
            continue
        shown = re.search(r"\(default: (.*)\)$", text)
        if opt in required:
            assert shown is None, (opt, text)
            continue
        assert shown, (opt, text)
        value = defaults[opt[2:].replace("-", "_")]
        if opt == "--critic-hidden":
            assert shown.group(1) == ",".join(map(str, value)), text
        elif opt == "--env-threads":
            assert value is None and shown.group(1) == "min(their number of environments, CPUs)", text
        elif opt == "--update-threads":
            assert value is None and shown.group(1) == "2 with 2 CPUs or more", text
        elif opt == "--constraint-problem":
            assert value is None and shown.group(1) == "--policy-file", text
        else:
            assert shown.group(1) == str(value), (opt, text)


def test_help_shows_every_default(capsys):
    from isim_rl import PPOConfig
    from isim_rl.__main__ import DEFAULT_POLICY, _parser, config_from_args
    from isim_rl.evaluate import EVAL_SEED
    from isim_rl import experiment

    required = ["--scenario", "--init", "--steps", "--seed", "--out"]
    args = _parser().parse_args(["train", "--scenario", "s", "--init", "random", "--steps", "7", "--seed", "3",
                                 "--out", "o"])
    defaults = {k: v for k, v in vars(args).items() if "--" + k.replace("_", "-") not in required and k != "command"}
    entries = help_of(lambda: main(["train", "--help"]), capsys)
    check_defaults(entries, defaults, required)
    # The defaults are those the code uses: PPOConfig's, the held-out seed, the shipped network.
    assert config_from_args(args) == PPOConfig(total_steps=7, seed=3)
    assert entries["--actor-lr"].endswith("(default: 0.0001)") and PPOConfig().actor_lr == 1e-4
    assert entries["--normalize-advantages"].endswith("(default: True)")
    assert args.eval_seed == EVAL_SEED and args.policy_file == str(DEFAULT_POLICY) and args.eval_every == 0

    args = _parser().parse_args(["eval", "--scenario", "s", "--policy", "p"])
    entries = help_of(lambda: main(["eval", "--help"]), capsys)
    check_defaults(entries, {"episodes": args.episodes, "eval_seed": args.eval_seed}, ["--scenario", "--policy"])
    assert entries["--episodes"].endswith("(default: 100)") and args.eval_seed == EVAL_SEED

    args = experiment._parser().parse_args(["--scenario", "s", "--out", "o"])
    entries = help_of(lambda: experiment.main(["--help"]), capsys)
    defaults = {k: v for k, v in vars(args).items() if k not in ("scenario", "out")}
    check_defaults(entries, defaults, ["--scenario", "--out"])
    assert entries["--steps"].endswith("(default: 150000)") and entries["--seeds"].endswith("(default: [1, 2, 3, 4, 5])")
    assert entries["--ablation-seeds"].endswith("(default: [1, 2, 3])")
