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
    subprocess.run([sys.executable, "-m", "isim_rl.experiment", "--scenario", str(scenario), "--seeds", "1", "2",
                    "--steps", "1024", "--eval-every", "512", "--eval-episodes", "8", "--lyapunov-penalty", "0.05", "--cli", CLI,
                    "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
    s = json.loads((out / "summary.json").read_text())
    assert [(r["init"], r["seed"]) for r in s["rows"]] == [("lyapunov", 1), ("lyapunov", 2), ("random", 1), ("random", 2),
                                                         ("lyapunov_penalised", 1), ("lyapunov_penalised", 2)]
    assert s["steps"] == s["steps_taken"] == 1024 and {r["steps_taken"] for r in s["rows"]} == {1024}  # 8 x 128
    assert "lyapunov_penalty: 0.05" in (out / "moving_target_lyapunov_penalty.yaml").read_text()
    # The Lyapunov start is the paper policy: the same held-out success for every seed, and it
    # hits some of the moving balloons; a random network hits none.
    lyap = [r for r in s["rows"] if r["init"].startswith("lyapunov")]
    assert {r["start_success"] for r in lyap} == {s["initial_success"]} and s["initial_success"] > 0
    assert all(r["start_success"] == 0 for r in s["rows"] if r["init"] == "random")
    for r in s["rows"]:
        assert 0 <= r["ci95"][0] <= r["final_success"] <= r["ci95"][1] <= 1
        assert 0 <= r["violation_x"] <= 1 and 0 <= r["violation_y"] <= 1
    # The initial network's verification is interceptsim verify's.
    subprocess.run([CLI, "verify", str(PAPER_POLICY), "--out", str(tmp_path / "v"), "--no-plots", "--quiet"], check=True)
    direct = json.loads((tmp_path / "v" / "verify.json").read_text())["full_roi"]
    assert s["verification"]["initial"] == {"x": direct["x"]["violation_fraction"], "y": direct["y"]["violation_fraction"]}
    assert (out / "curves.png").stat().st_size > 10000
    table = (out / "table.md").read_text()
    assert table.count("\n| lyapunov |") == 2 and table.count("\n| random |") == 2
    assert table.count("\n| lyapunov_penalised |") == 2
