"""isim_reports.results.write_atomic and save_figure: an output file is written whole or not at
all, a failed write leaves the previous file and no temporary behind, and the result is readable
by everyone (0644), like the C++ side's outputs."""
import os
import stat

import pytest

from isim_reports import results


def _listing(folder):
    return sorted(os.listdir(folder))


def test_replaces_whole_and_is_world_readable(tmp_path):
    path = tmp_path / "table.md"
    path.write_text("old\n")
    results.write_atomic(str(path), lambda f: f.write("new\n"))
    assert path.read_text() == "new\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert _listing(tmp_path) == ["table.md"]


def test_failed_write_keeps_the_previous_file(tmp_path):
    path = tmp_path / "benchmark.json"
    path.write_text("{\"finished\": true}\n")

    def half_then_fail(f):
        f.write("{\"partial\": ")
        raise RuntimeError("interrupted")

    with pytest.raises(RuntimeError, match="interrupted"):
        results.write_atomic(str(path), half_then_fail)
    assert path.read_text() == "{\"finished\": true}\n"
    assert _listing(tmp_path) == ["benchmark.json"]


def test_save_figure_writes_a_png_readable_by_all(tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(2, 1))
    ax.plot([0, 1], [0, 1])
    path = tmp_path / "f.png"
    results.save_figure(fig, str(path))
    plt.close(fig)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert _listing(tmp_path) == ["f.png"]
