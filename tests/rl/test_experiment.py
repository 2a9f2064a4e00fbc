"""The experiment's smoke version (isim_rl.experiment, a few thousand steps): every training,
the verification of every network, the curves, the table and the summary, consistent with each
other and with a direct `interceptsim verify` of the initial network."""
import json
import subprocess
import sys

from conftest import CLI, PAPER_POLICY, SOURCE


def test_experiment_smoke(tmp_path):
    out = tmp_path / "exp"
    scenario = SOURCE / "scenarios" / "moving_target.yaml"
    arms = ["lyapunov", "random", "lyapunov_penalised", "kl_init", "keep_start", "constrained"]
    subprocess.run([sys.executable, "-m", "isim_rl.experiment", "--scenario", str(scenario), "--seeds", "1", "2",
                    "--ablation-seeds", "1", "--arms", *arms, "--steps", "1024", "--eval-every", "512",
                    "--eval-episodes", "8", "--lyapunov-penalty", "0.05", "--certify-max-depth", "10", "--cli", CLI,
                    "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    s = json.loads((out / "summary.json").read_text())
    assert [(r["arm"], r["seed"]) for r in s["rows"]] == [
        ("lyapunov", 1), ("lyapunov", 2), ("random", 1), ("lyapunov_penalised", 1), ("kl_init", 1),
        ("keep_start", 1), ("keep_start", 2), ("constrained", 1)]
    assert s["recommended_arm"] == "keep_start" and set(s["arms"]) == set(arms)
    assert (out / "runs" / "keep_start_2" / "curve.csv").is_file()
    assert s["steps"] == s["steps_taken"] == 1024 and {r["steps_taken"] for r in s["rows"]} == {1024}  # 8 x 128
    assert "lyapunov_penalty: 0.05" in (out / "moving_target_lyapunov_penalty.yaml").read_text()
    # The runs train with their arm's options (the train log's configuration echo in policy.json).
    cfg = json.loads((out / "runs" / "kl_init_1" / "policy.json").read_text())["training"]["ppo_config"]
    assert cfg["kl_init_coef"] == 1.0 and cfg["critic_warmup_updates"] == 0
    # The Lyapunov start is the paper policy: the same held-out success for every seed, and it
    # hits some of the moving balloons; a random network hits none.
    lyap = [r for r in s["rows"] if r["init"] == "lyapunov"]
    assert {r["start_success"] for r in lyap} == {s["initial_success"]} and s["initial_success"] > 0
    assert all(r["start_success"] == 0 for r in s["rows"] if r["init"] == "random")
    lo, hi = s["initial_ci95"]
    assert lo < s["initial_success"] < hi
    for r in s["rows"]:
        assert 0 <= r["ci95"][0] <= r["final_success"] <= r["ci95"][1] <= 1
        assert 0 <= r["violation_x"] <= 1 and 0 <= r["violation_y"] <= 1
        assert 0 <= r["auc"] <= 1 and 0 <= r["worst_success"] <= 1
        assert r["below_initial_lower_bound"] == (r["worst_success"] < lo)
    # The initial network's verification is interceptsim verify's.
    subprocess.run([CLI, "verify", str(PAPER_POLICY), "--out", str(tmp_path / "v"), "--no-plots", "--quiet"], check=True)
    direct = json.loads((tmp_path / "v" / "verify.json").read_text())["full_roi"]
    assert s["verification"]["initial"] == {"x": direct["x"]["violation_fraction"], "y": direct["y"]["violation_fraction"]}
    assert (out / "curves.png").stat().st_size > 10000
    table = (out / "table.md").read_text()
    assert table.count("\n| lyapunov |") == 3 and table.count("\n| random |") == 2  # 2 runs + 1 / 1 + 1 summary rows
    assert table.count("\n| keep_start |") == 3 and "Selection rule" in table
    # The constrained arm trained with the constraint, and certify ran on the initial network and
    # the certified arms' networks: the initial one as a direct certify at the same depth says.
    cfg = json.loads((out / "runs" / "constrained_1" / "policy.json").read_text())["training"]["ppo_config"]
    assert cfg["lyapunov_constraint"] is True and cfg["guard_every"] == 1
    assert set(s["certified"]) == {"initial", "lyapunov_1", "lyapunov_2", "lyapunov_penalised_1", "keep_start_1",
                                   "keep_start_2", "constrained_1"}
    subprocess.run([CLI, "certify", str(PAPER_POLICY), "--out", str(tmp_path / "c"), "--no-plots", "--max-depth", "10"],
                   check=True, stdout=subprocess.DEVNULL)
    direct = json.loads((tmp_path / "c" / "certify.json").read_text())["axes"]
    for axis in ("x", "y"):
        got = s["certified"]["initial"][axis]
        assert got == {k: direct[axis][f"{k}_fraction"] for k in ("safe", "violating", "undecided")}
        assert abs(sum(got.values()) - 1) < 1e-9
    assert not list((out / "runs" / "constrained_1" / "certify").glob("*.csv"))  # the big CSVs removed
    assert set(s["constrained_goal"]) == {"success_ge_0_95_every_seed", "safe_ge_initial_both_axes",
                                          "violation_le_initial_both_axes"}
    assert table.count("\n| constrained, seed 1 |") == 1 and "Before and after" in table
