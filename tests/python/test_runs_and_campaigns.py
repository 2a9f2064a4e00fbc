"""fly() and batch() from Python: the CLI's runs, as dicts and numpy arrays."""
import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest

import interceptsim as isim
from conftest import CLI, PAPER


def test_load_scenario_describes_the_file():
    s = isim.load_scenario(PAPER)
    assert s["name"] == "paper_balloon_15ms" and s["policy"] == "paper_nn" and s["runs"] == 200
    assert [v[0] for v in s["vary"]] == ["target.position_ned_m[0]", "target.position_ned_m[1]",
                                         "target.position_ned_m[2]"]
    assert "rl:" in s["resolved_yaml"]
    text, seed = isim.resolve(PAPER, run=3)
    assert seed != 1 and "position_ned_m" in text


def test_fly_equals_the_cli(work):
    result, traj = isim.fly(PAPER, seed=4)
    subprocess.run([CLI, "fly", str(PAPER), "--seed", "4", "--out", str(work / "f")], check=True,
                   stdout=subprocess.DEVNULL)
    cli = json.loads((work / "f" / "result.json").read_text())
    for k in ("termination", "hit", "miss_distance_m", "t_end_s", "rate_ticks", "integrator_steps"):
        assert result[k] == cli[k], k
    csv = np.loadtxt(work / "f" / "trajectory.csv", delimiter=",", skiprows=1)
    header = (work / "f" / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert list(traj) == header
    for i, name in enumerate(header):  # the CSV has 10 significant digits
        np.testing.assert_allclose(traj[name], csv[:, i], rtol=1e-9, atol=1e-12)


def test_batch_rows_as_records_and_numpy(work):
    rows = isim.batch(PAPER, runs=5, jobs=2)
    assert [r["run"] for r in rows] == [0, 1, 2, 3, 4]
    arr = isim.batch(PAPER, out=work / "b", runs=5, jobs=1, as_="numpy")
    assert arr.dtype.names[:2] == ("run", "cell") and arr["run"].dtype == np.int64
    assert arr["seed"].dtype == np.uint64 and list(arr["seed"]) == [r["seed"] for r in rows]
    np.testing.assert_array_equal(arr["miss_distance_m"], [r["miss_distance_m"] for r in rows])
    assert (work / "b" / "summary.json").exists()
    with pytest.raises(ValueError, match="as_"):
        isim.batch(PAPER, runs=1, as_="excel")


def test_batch_as_pandas_when_pandas_is_there():
    pandas = pytest.importorskip("pandas")
    df = isim.batch(PAPER, runs=3, jobs=1, as_="pandas")
    assert isinstance(df, pandas.DataFrame) and list(df["run"]) == [0, 1, 2]


@pytest.mark.parametrize("how", ["absent", "blocked"])
def test_batch_as_pandas_without_pandas_names_the_debian_package(work, monkeypatch, how):
    """absent: pandas not installed (Debian's python3 without python3-pandas); blocked: an
    installed pandas hidden (sys.modules["pandas"] = None makes `import pandas` fail)."""
    if how == "blocked":
        monkeypatch.setitem(sys.modules, "pandas", None)
    elif importlib.util.find_spec("pandas") is not None:
        pytest.skip("pandas is installed")
    with pytest.raises(ImportError) as e:
        isim.batch(PAPER, out=work / "p", runs=2, jobs=1, as_="pandas")
    assert isinstance(e.value, ModuleNotFoundError) and e.value.name == "pandas"
    assert "as_='pandas' needs pandas: apt-get install python3-pandas" in str(e.value)
    assert not (work / "p").exists()  # refused before the campaign ran
