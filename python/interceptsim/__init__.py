"""InterceptSim from Python: scenario files, single runs and campaigns, policy files, and
Gymnasium-style reinforcement-learning environments of the closed loop.

    import interceptsim as isim
    s = isim.load_scenario("scenarios/paper_balloon_15ms.yaml")   # validated as the CLI does
    result, trajectory = isim.fly("scenarios/paper_balloon_15ms.yaml", run=0)
    rows = isim.batch("scenarios/paper_balloon_15ms.yaml", runs=20)
    env = isim.InterceptEnv("scenarios/paper_balloon_15ms.yaml")
    problem = isim.LyapunovProblem(isim.PolicyFile("policy/networks/paper_ibvs.json"), "x")

Bad input raises interceptsim.InputError (a ValueError) with the CLI's message (file:line:key).
"""
import csv
import os
import tempfile

from . import _core
from ._core import InputError, LyapunovProblem, PolicyFile

# The folder of the shipped scenarios, vehicles and networks (the source tree, or the installed
# share/interceptsim): isim::DataDir() of the C++ side.
DATA_DIR = _core.data_dir
from .env import InterceptEnv, VectorInterceptEnv
from .gym_compat import AutoresetMode
from .spaces import Box, HAVE_GYMNASIUM

__all__ = ["DATA_DIR", "InputError", "PolicyFile", "LyapunovProblem", "InterceptEnv", "VectorInterceptEnv", "Box", "AutoresetMode",
           "load_scenario", "validate_scenario", "resolve", "fly", "batch", "HAVE_GYMNASIUM"]


def load_scenario(path):
    """The scenario file at `path`, validated (every section, the campaign included): a dict with
    name, description, path, policy, sensor, runs (the campaign's total), cells, campaign_seed,
    vary (path, kind, values) and resolved_yaml (every default written out)."""
    return _core.load_scenario(os.fspath(path))


def validate_scenario(path):
    """Raises InputError naming file:line:key if the scenario file is invalid."""
    _core.load_scenario(os.fspath(path))


def resolve(path, run=None):
    """The resolved YAML of the scenario, or of campaign run `run` (its sampled values set),
    and that run's seed (1 for the base scenario): (yaml_text, seed)."""
    if run is None:
        return _core.load_scenario(os.fspath(path))["resolved_yaml"], 1
    return _core.resolve_run(os.fspath(path), int(run))


def fly(path, seed=1, run=None):
    """Flies the scenario once, as `interceptsim fly PATH --seed SEED` does (or campaign run
    `run` with its sampled values and seed, as `batch` flies its row `run`). Returns
    (result, trajectory): result as result.json holds it, trajectory a dict of numpy arrays
    keyed by trajectory.csv's columns, at full precision."""
    return _core.fly(os.fspath(path), int(seed), -1 if run is None else int(run))


def _number(text):
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _pandas():
    """The pandas module (optional), or ModuleNotFoundError naming Debian's package."""
    try:
        import pandas
    except ModuleNotFoundError as e:
        if e.name != "pandas":  # pandas is there but broken: its own error says more
            raise
        raise ModuleNotFoundError("as_='pandas' needs pandas: apt-get install python3-pandas "
                                  "(or use as_='records' or 'numpy')", name="pandas") from e
    return pandas


def _read_runs(path, as_):
    if as_ == "pandas":
        return _pandas().read_csv(path, keep_default_na=False, na_values=[""])
    with open(path, newline="") as f:
        rows = [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)]
    if as_ == "records":
        return rows
    import numpy as np
    if not rows:
        return np.zeros(0)
    fields = []
    for name in rows[0]:
        vals = [r[name] for r in rows]
        if all(isinstance(v, int) for v in vals):
            fields.append((name, "u8" if max(vals) >= 2**63 else "i8"))  # seeds are 64-bit unsigned
        elif all(v is None or isinstance(v, (int, float)) for v in vals):
            fields.append((name, "f8"))
        else:
            fields.append((name, "O"))
    out = np.zeros(len(rows), dtype=fields)
    for i, r in enumerate(rows):
        out[i] = tuple(float("nan") if (v is None and t == "f8") else ("" if v is None else v)
                       for (n, t), v in zip(fields, r.values()))
    return out


def batch(path, out=None, runs=None, jobs=None, resume=False, traces=False, as_="records"):
    """Runs the scenario's campaign as `interceptsim batch` does (the same rows), into `out` (a
    temporary directory when None) and returns its runs.csv as a list of dicts (as_="records"),
    a numpy structured array ("numpy") or a pandas DataFrame ("pandas", if pandas is installed:
    without it, ModuleNotFoundError naming python3-pandas, before anything runs).
    runs: runs per cell (campaign.runs by default); jobs: worker threads (all CPUs by default)."""
    if as_ not in ("records", "numpy", "pandas"):
        raise ValueError(f"as_ must be 'records', 'numpy' or 'pandas', not {as_!r}")
    if as_ == "pandas":
        _pandas()  # not after the campaign
    if out is None:
        with tempfile.TemporaryDirectory(prefix="interceptsim_batch_") as d:
            _core.batch(os.fspath(path), d, int(runs or 0), int(jobs or 0), False, bool(traces))
            return _read_runs(os.path.join(d, "runs.csv"), as_)
    _core.batch(os.fspath(path), os.fspath(out), int(runs or 0), int(jobs or 0), bool(resume), bool(traces))
    return _read_runs(os.path.join(os.fspath(out), "runs.csv"), as_)
