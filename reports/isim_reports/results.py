"""Reading InterceptSim result files and saving figures atomically."""

import csv
import json
import os
import tempfile

import numpy as np


def read_json(path):
    """Parses a JSON result document."""
    with open(path, "r", encoding="utf-8") as f:
        return json.load(f)


def read_table(path):
    """Reads a CSV with a header row into {column name: float numpy array}.

    Lines starting with '#' are comments (dataset files carry counts there).
    """
    with open(path, "r", encoding="utf-8", newline="") as f:
        header = None
        for line in f:
            if not line.startswith("#"):
                header = next(csv.reader([line]))
                break
        if header is None:
            raise ValueError(f"{path}: empty table")
        data = np.loadtxt(f, delimiter=",", comments="#", ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: rows do not match the header ({len(header)} columns)")
    return {name: data[:, i] for i, name in enumerate(header)}


def grid_from_table(table, x_name, y_name, value_name):
    """Reshapes a table sampled on a full grid (x fastest) into (x, y, Z[y, x])."""
    x = np.unique(table[x_name])
    y = np.unique(table[y_name])
    v = table[value_name]
    if v.size != x.size * y.size:
        raise ValueError(f"{value_name}: {v.size} values do not fill a {x.size}x{y.size} grid")
    return x, y, v.reshape(y.size, x.size)


def write_atomic(path, write, binary=False):
    """Writes `path` whole or not at all: write(f) fills a temporary file in the same folder,
    which then replaces `path` by a rename (readable by all, like any other output file)."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    try:
        with (os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8", newline="")) as f:
            write(f)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def save_figure(fig, path, dpi=130):
    """Writes a figure atomically (write_atomic) as PNG."""
    write_atomic(path, lambda f: fig.savefig(f, dpi=dpi, format="png"), binary=True)
