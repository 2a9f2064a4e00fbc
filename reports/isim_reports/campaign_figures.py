"""Campaign-level figures of the report, drawn from runs.csv rows and the policy traces.
The caller passes the valid runs (no run errors, campaign_stats.is_run_error) to the miss
distance, impact point and time figures; the cell figure counts hits over each cell's valid runs.

Each function draws one PNG at `path` (through results.save_figure) and returns True, or
returns False without writing when there is nothing to draw.
"""

import math
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from isim_reports import campaign_stats, results  # noqa: E402

DPI = 110
HIT_COLOUR, MISS_COLOUR, RUN_ERROR_COLOUR = "#2a9d3f", "#d1495b", "#9a9a9a"


def _save(fig, path):
    fig.tight_layout()
    results.save_figure(fig, path, dpi=DPI)
    plt.close(fig)
    return True


def _finite(runs, key):
    return np.array([r[key] for r in runs if math.isfinite(r[key])], dtype=float)


def _bin_count(n):
    """Histogram bins for n values: twice sqrt(n), at least 8, at most 40."""
    return min(40, max(8, int(np.sqrt(n)) * 2))


def _label(ax, xlabel, ylabel, title, grid=False, **legend):
    """Axis labels and title, a light grid if `grid`, the legend (font size 8; `legend`: its other arguments)."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if grid:
        ax.grid(alpha=0.3)
    ax.legend(fontsize=8, **legend)


def _runs_histogram_labels(ax, v, median_colour, unit, xlabel, title):
    """A histogram's median line (labelled in `unit`), axis labels (y: runs), title and legend."""
    median = campaign_stats.quantile(v, 0.5)
    ax.axvline(median, color=median_colour, lw=1.2, label="median %.3g %s" % (median, unit))
    _label(ax, xlabel, "runs", title)


def miss_histogram(runs, hit_radius_m, path):
    """Histogram of the miss distance, hits and misses stacked, hit radius marked."""
    hits = np.array([r["miss_distance_m"] for r in runs if r["hit"] and math.isfinite(r["miss_distance_m"])])
    miss = np.array([r["miss_distance_m"] for r in runs if not r["hit"] and math.isfinite(r["miss_distance_m"])])
    allv = np.concatenate([hits, miss])
    if allv.size == 0:
        return False
    fig, ax = plt.subplots(figsize=(7, 4))
    # Bin width from the data (not the hit radius), the axis wide enough to show the radius.
    width = max(float(allv.max()), 1e-6) * 1.02 / _bin_count(allv.size)
    bins = np.arange(0.0, max(float(allv.max()), hit_radius_m) * 1.02 + width, width)
    ax.hist([hits, miss], bins=bins, stacked=True, color=[HIT_COLOUR, MISS_COLOUR],
            label=["hit (%d)" % hits.size, "miss (%d)" % miss.size], edgecolor="white", linewidth=0.5)
    ax.axvline(hit_radius_m, color="black", ls="--", lw=1, label="hit radius %.3g m" % hit_radius_m)
    _runs_histogram_labels(ax, allv, "#1f4e9c", "m", "miss distance (closest approach, centre to centre) (m)",
                           "Miss distance, %d runs with a closest approach" % allv.size)
    return _save(fig, path)


def miss_cdf(runs, hit_radius_m, path):
    """Empirical CDF of the miss distance with the median and p95 marked."""
    v = np.sort(_finite(runs, "miss_distance_m"))
    if v.size == 0:
        return False
    fig, ax = plt.subplots(figsize=(7, 4))
    frac = np.arange(1, v.size + 1) / v.size
    ax.step(np.concatenate([[0.0], v]), np.concatenate([[0.0], frac]), where="post", color="#1f4e9c",
            lw=1.5, label="empirical CDF")
    ax.axvline(hit_radius_m, color="black", ls="--", lw=1, label="hit radius %.3g m" % hit_radius_m)
    for q, style in ((0.5, ":"), (0.95, "-.")):
        x = campaign_stats.quantile(v, q)
        ax.plot([x], [q], "o", color="#d1495b", ms=4)
        ax.axhline(q, color="grey", ls=style, lw=0.8)
        ax.annotate("p%d = %.3g m" % (round(100 * q), x), (x, q), textcoords="offset points",
                    xytext=(6, -12), fontsize=8)
    ax.set_xlim(0, max(v[-1], hit_radius_m) * 1.05)
    ax.set_ylim(0, 1.02)
    _label(ax, "miss distance (m)", "fraction of runs with miss <= d", "Miss distance CDF (%d runs)" % v.size,
           grid=True, loc="lower right")
    return _save(fig, path)


def impact_points(runs, hit_radius_m, cep_m, path):
    """Closest-approach offsets in the target plane with the CEP circle and the hit radius."""
    pts = [(r["impact_h_m"], r["impact_v_m"], r["hit"]) for r in runs
           if math.isfinite(r["impact_h_m"]) and math.isfinite(r["impact_v_m"])]
    if not pts:
        return False
    h, v, hit = (np.array(x) for x in zip(*pts))
    hit = hit.astype(bool)
    fig, ax = plt.subplots(figsize=(6.2, 5.6))
    ax.scatter(h[hit], v[hit], s=14, color=HIT_COLOUR, marker="o", label="hit (%d)" % hit.sum(), zorder=3)
    ax.scatter(h[~hit], v[~hit], s=22, color=MISS_COLOUR, marker="x", label="miss (%d)" % (~hit).sum(), zorder=3)
    ax.add_patch(Circle((0, 0), hit_radius_m, fill=False, color="black", lw=1.2,
                        label="hit radius %.3g m" % hit_radius_m))
    if cep_m is not None:
        ax.add_patch(Circle((0, 0), cep_m, fill=False, color="#1f4e9c", ls="--", lw=1.2,
                            label="CEP %.3g m" % cep_m))
    ax.plot([0], [0], "+", color="black", ms=10, label="target centre")
    ext = max(float(np.max(np.abs(np.concatenate([h, v])))), hit_radius_m, cep_m or 0.0) * 1.15
    ax.set_xlim(-ext, ext)
    ax.set_ylim(ext, -ext)  # down is down
    ax.set_aspect("equal")
    _label(ax, "horizontal offset, right of the approach (m)", "vertical offset, down (m)",
           "Impact points in the target plane (%d runs)" % h.size, grid=True, loc="upper right")
    return _save(fig, path)


def _cell_counts(runs):
    """{cell: (valid runs, hits)}; a cell whose runs all errored has (0, 0)."""
    counts = {}
    for r in runs:
        n, k = counts.get(r["cell"], (0, 0))
        if campaign_stats.is_run_error(r["termination"]):
            counts[r["cell"]] = (n, k)
        else:
            counts[r["cell"]] = (n + 1, k + int(r["hit"]))
    return counts


def _short(path):
    return path if len(path) <= 28 else "..." + path[-25:]


def _heat(ax, rows, cols, grid, ylabel, xlabel, title):
    """grid[i][j] = (n, k) for rows[i], cols[j]; draws rate colours with k/n labels (no y label
    when `ylabel` is None)."""
    rate = np.array([[k / n if n else np.nan for (n, k) in row] for row in grid], dtype=float)
    img = ax.imshow(np.ma.masked_invalid(rate), cmap="RdYlGn", vmin=0, vmax=1, origin="lower",
                    aspect="auto")
    for i, row in enumerate(grid):
        for j, (n, k) in enumerate(row):
            dark = n and not 0.2 <= k / n <= 0.8  # the ends of RdYlGn are dark
            ax.text(j, i, "%d/%d" % (k, n) + ("\n%.2f" % (k / n) if n else ""), ha="center",
                    va="center", fontsize=8, color="white" if dark else "black")
    ax.set_xticks(range(len(cols)), ["%g" % c for c in cols])
    ax.set_yticks(range(len(rows)), ["%g" % r for r in rows])
    ax.set_xlabel(_short(xlabel))
    if ylabel:
        ax.set_ylabel(_short(ylabel))
    if title:
        ax.set_title(title, fontsize=9)
    return img


def cell_success(runs, dims, cell_values, path):
    """Success rate (hits / valid runs) over the grid cells: bars (1 grid dimension), a heat map
    (2), one heat map per value of the first dimension (3), or the first two dimensions pooled
    over the rest."""
    counts = _cell_counts(runs)
    if len(counts) < 2 and len(cell_values) < 2:
        return False
    if not dims:
        cells = sorted(counts)
        n = np.array([counts[c][0] for c in cells])
        k = np.array([counts[c][1] for c in cells])
        return _bars(["cell %d" % c for c in cells], n, k, "grid cell", path)
    cells_at = {}
    for cell, values in cell_values.items():
        cells_at.setdefault(values, []).append(cell)

    def pooled(select):
        n = k = 0
        for values, cells in cells_at.items():
            if select(values):
                for c in cells:
                    cn, ck = counts.get(c, (0, 0))
                    n, k = n + cn, k + ck
        return n, k

    axes_values = [sorted({v[i] for v in cell_values.values()}) for i in range(len(dims))]
    if len(dims) == 1:
        nk = [pooled(lambda v, x=x: v[0] == x) for x in axes_values[0]]
        return _bars(["%g" % x for x in axes_values[0]], np.array([a for a, _ in nk]),
                     np.array([b for _, b in nk]), dims[0], path)
    if len(dims) == 3:
        panels = [(lambda v, z=z: v[0] == z, "%s = %g" % (_short(dims[0]), z)) for z in axes_values[0]]
        rdim, cdim = 1, 2
    else:
        rest = "" if len(dims) == 2 else "pooled over %s" % ", ".join(_short(d) for d in dims[2:])
        panels = [(lambda v: True, rest)]
        rdim, cdim = 0, 1
    fig, axes = plt.subplots(1, len(panels), figsize=(min(16, 2.2 + 3.6 * len(panels)), 4.4), squeeze=False,
                             layout="constrained")
    img = None
    for p, (ax, (sel, title)) in enumerate(zip(axes[0], panels)):
        grid = [[pooled(lambda v, a=a, b=b, s=sel: s(v) and v[rdim] == a and v[cdim] == b)
                 for b in axes_values[cdim]] for a in axes_values[rdim]]
        img = _heat(ax, axes_values[rdim], axes_values[cdim], grid, dims[rdim] if p == 0 else None,
                    dims[cdim], title)
    fig.colorbar(img, ax=list(axes[0]), label="success rate (hits / valid runs)", shrink=0.9)
    fig.suptitle("Success rate per sweep cell (labels: hits/valid runs)", fontsize=10)
    results.save_figure(fig, path, dpi=DPI)
    plt.close(fig)
    return True


def _bars(labels, n, k, xlabel, path):
    rate = np.where(n > 0, k / np.maximum(n, 1), np.nan)
    ci = [campaign_stats.wilson(int(b), int(a)) for a, b in zip(n, k)]
    lo = np.array([max(0.0, r - c[0]) if a else 0.0 for r, c, a in zip(rate, ci, n)])
    hi = np.array([max(0.0, c[1] - r) if a else 0.0 for r, c, a in zip(rate, ci, n)])
    fig, ax = plt.subplots(figsize=(max(6, 0.7 * len(labels) + 2), 4))
    x = np.arange(len(labels))
    ax.bar(x, np.nan_to_num(rate), color="#5b8fd1", yerr=[lo, hi], capsize=3, ecolor="black")
    ax.set_xticks(x, ["%s\n%d/%d" % (lab, k[i], n[i]) for i, lab in enumerate(labels)],
                  rotation=0 if len(labels) < 10 else 60, fontsize=8)
    ax.set_ylim(0, 1.08)
    ax.set_xlabel(_short(xlabel))
    ax.set_ylabel("success rate (hits / valid runs)")
    ax.set_title("Success rate per sweep cell, 95 % Wilson intervals (labels: hits/valid runs)", fontsize=9)
    return _save(fig, path)


def _on_grid(t, y, valid, grid, dt):
    """Samples (t, y) at the grid times: the nearest sample within dt/2, NaN where the target
    was not valid or the run was not flying. Needs t.size >= 2 (sorted)."""
    i = np.clip(np.searchsorted(t, grid), 1, t.size - 1)
    near = np.where(np.abs(t[i] - grid) < np.abs(t[i - 1] - grid), i, i - 1)
    ok = (np.abs(t[near] - grid) <= dt / 2) & (valid[near] > 0.5)
    return np.where(ok, y[near], np.nan)


def pbar_bundle(traces, total_runs, path):
    """p̄_x, p̄_y vs time for every traced run (thin lines) and their median over the runs
    (drawn while at least half of them are still flying); samples without a target masked."""
    traces = [(run, t) for run, t in traces if t is not None and t["t_s"].size > 1]
    if not traces:
        return False
    dts = [float(np.median(np.diff(t["t_s"]))) for _, t in traces]
    dt = max(1e-3, float(np.median(dts)))
    t0 = min(float(t["t_s"][0]) for _, t in traces)
    t1 = max(float(t["t_s"][-1]) for _, t in traces)
    grid = t0 + dt * np.arange(int(round((t1 - t0) / dt)) + 1)
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.6), sharex=True)
    stride = max(1, len(traces) // 300)  # draw at most ~300 lines, the median uses all
    for ax, key, name in ((axes[0], "p_bar_x", r"$\bar p_x$"), (axes[1], "p_bar_y", r"$\bar p_y$")):
        stack = []
        for j, (run, t) in enumerate(traces):
            y = np.where(t["target_valid"] > 0.5, t[key], np.nan)
            if j % stride == 0:
                ax.plot(t["t_s"], y, color="#7a8ca8", lw=0.5, alpha=0.35)
            stack.append(_on_grid(t["t_s"], t[key], t["target_valid"], grid, dt))
        stack = np.array(stack)
        alive = sum(((grid >= t["t_s"][0] - dt / 2) & (grid <= t["t_s"][-1] + dt / 2)).astype(int)
                    for _, t in traces)
        enough = alive >= max(1, (len(traces) + 1) // 2)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns: no detection
            med = np.nanmedian(stack, axis=0)
        med[~enough] = np.nan
        ax.plot(grid, med, color="#c0392b", lw=1.8, label="median over runs")
        ax.axhline(0, color="black", lw=0.6)
        ax.set_ylabel(name + " (normalised image coordinate)")
        ax.grid(alpha=0.3)
    axes[0].plot([], [], color="#7a8ca8", lw=0.8, label="one run (%d of %d drawn)" % (
        len(traces[::stride]), total_runs))
    axes[0].legend(fontsize=8, loc="upper right")
    axes[1].set_xlabel("time (s)")
    axes[0].set_title("Image error of every run (policy ticks with a detection)")
    return _save(fig, path)


def time_to_closest(runs, path):
    v = _finite(runs, "time_to_closest_s")
    if v.size == 0:
        return False
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.hist(v, bins=_bin_count(v.size), color="#5b8fd1", edgecolor="white")
    _runs_histogram_labels(ax, v, "#c0392b", "s", "time of closest approach (s, simulation time)",
                           "Time to closest approach (%d runs)" % v.size)
    return _save(fig, path)


def terminations(counts, path):
    """Horizontal bars of the termination reasons (every run; run errors grey), annotated with counts."""
    if not counts:
        return False
    items = sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))
    fig, ax = plt.subplots(figsize=(7, 0.9 + 0.45 * len(items)))
    names = [k for k, _ in items]
    vals = [v for _, v in items]
    colours = [HIT_COLOUR if k == "hit" else RUN_ERROR_COLOUR if campaign_stats.is_run_error(k) else "#5b8fd1"
               for k in names]
    ax.barh(range(len(items)), vals, color=colours)
    total = sum(vals)
    for i, v in enumerate(vals):
        ax.text(v, i, " %d (%.1f %%)" % (v, 100.0 * v / total), va="center", fontsize=8)
    ax.set_yticks(range(len(items)), names)
    ax.invert_yaxis()
    ax.set_xlim(0, max(vals) * 1.25)
    ax.set_xlabel("runs")
    errors = sum(v for k, v in items if campaign_stats.is_run_error(k))
    ax.set_title("Termination reasons (%d runs%s)" % (total, ", %d run errors in grey" % errors if errors else ""))
    return _save(fig, path)
