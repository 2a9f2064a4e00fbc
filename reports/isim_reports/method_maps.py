"""Figures of the paper's method, drawn from the files `interceptsim verify|particle|certify` write.

  python3 -m isim_reports.method_maps verify DIR    # DIR/verify.json + DIR/map_*.csv
      -> DIR/verify_maps.png (the paper's D-sign figure: pbar vs c_z at the reference slice,
         one panel per axis) and DIR/verify_all_maps.png (every configured map)
  python3 -m isim_reports.method_maps particle DIR  # DIR/particle.json, traj_*.csv, map_*.csv
      -> DIR/particle_trajectories.png (trajectories over the D maps; top: policy fed the true
         c_z, bottom: fed the fixed c_z, as in the paper's simplified-simulation figure)
  python3 -m isim_reports.method_maps certify DIR   # DIR/certify.json + DIR/certify_map_*.csv
      -> DIR/certify_maps.png (the certificate's boxes cut by verify's slices, one row per axis)

Colours: purple where D < 0 (darker: more negative), green where D >= 0 (the almost-Lyapunov
violations, also marked with dots so thin slivers stay visible). The certificate's maps use the
same two for proven safe (D < 0) and proven violating boxes, amber for undecided and grey for the
excluded neighbourhood of the equilibrium. Exit status 3 when matplotlib is missing, 2 for
unusable input.
"""
import csv

import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap, Normalize
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.stderr.write(
        "isim_reports: matplotlib is not available for %s (%s); "
        "Debian: apt-get install python3-matplotlib\n" % (sys.executable, e))
    sys.exit(3)

import numpy as np

from isim_reports import results

AXIS_LABEL = {"pbar_x": r"$\bar p_x$", "pbar_y": r"$\bar p_y$"}


def d_colormap():
    """Purple (most negative, dark) -> light -> green (positive)."""
    neg = plt.get_cmap("Purples")(np.linspace(1.0, 0.12, 128))
    pos = plt.get_cmap("Greens")(np.linspace(0.35, 1.0, 128))
    return ListedColormap(np.vstack([neg, pos]), name="isim_d_sign")


def signed_log(d, lin):
    """sign(D) log10(1 + |D| / lin): keeps the sign, compresses the 1/c_z range of |D|."""
    return np.sign(d) * np.log10(1.0 + np.abs(d) / lin)


def draw_map(ax, table, pbar_name, title, fig=None):
    """Draws one D map (pbar horizontal, c_z vertical) on `ax`; returns the image."""
    x, y, d = results.grid_from_table(table, pbar_name, "c_z_m", "D")
    # Violations: D >= 0 where V > 0 (at pbar = 0, V = W = 0 and D = 0 by construction).
    _, _, v = results.grid_from_table(table, pbar_name, "c_z_m", "V")
    checked = v > 0
    finite = np.abs(d[np.isfinite(d)])
    vmax = float(finite.max()) if finite.size and finite.max() > 0 else 1.0
    lin = max(vmax * 1e-4, 1e-12)
    tmax = float(signed_log(vmax, lin))
    # The maps are uniform grids: one image draws much faster than a mesh of quads.
    dx = (x[-1] - x[0]) / max(1, x.size - 1)
    dy = (y[-1] - y[0]) / max(1, y.size - 1)
    img = ax.imshow(np.ma.masked_where(~checked, signed_log(d, lin)), cmap=d_colormap(),
                    norm=Normalize(-tmax, tmax), origin="lower", aspect="auto",
                    interpolation="nearest",
                    extent=(x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2))
    viol = ~(d < 0) & checked
    if viol.any():
        xx, yy = np.meshgrid(x, y)
        ax.scatter(xx[viol], yy[viol], s=2, color="#00a000", marker=".", linewidths=0,
                   label="D >= 0")
    frac = float(viol.sum()) / max(1, int(checked.sum()))
    ax.set_xlabel(AXIS_LABEL.get(pbar_name, pbar_name))
    ax.set_ylabel(r"$c_z$ (m)")
    ax.set_title(title, fontsize=9)
    ax.text(0.02, 0.98, "D >= 0: %.3f %%" % (100 * frac), transform=ax.transAxes, va="top",
            fontsize=8, bbox=dict(boxstyle="round", fc="white", alpha=0.8))
    if fig is not None:
        kmax = int(np.floor(np.log10(vmax)))
        ks = sorted({kmax, kmax - 2})
        values = [-(10.0 ** k) for k in reversed(ks)] + [0.0] + [10.0 ** k for k in ks]
        cb = fig.colorbar(img, ax=ax, label="D (signed log scale)",
                          ticks=[float(signed_log(t, lin)) for t in values])
        cb.ax.set_yticklabels(["%g" % t for t in values])
    return img


def slice_title(entry):
    return "%s axis: D at $v_z$=%g m/s, $\\omega_y$=%g rad/s%s" % (
        entry["axis"], entry["v_z_mps"], entry["omega_y_radps"],
        (", $\\bar p_x$=%g" % entry["pbar_other"]) if entry["axis"] == "y" else "")


def map_grid(maps, draw, bottom, top, hspace):
    """A figure of every map: one row per axis, one column per slice; draw(fig, ax, entry) draws
    one panel."""
    rows = [[m for m in maps if m["axis"] == axis] for axis in ("x", "y")]
    rows = [r for r in rows if r]
    ncol = max(len(r) for r in rows)
    fig, axes = plt.subplots(len(rows), ncol, figsize=(5.0 * ncol, 4.1 * len(rows)), squeeze=False)
    fig.subplots_adjust(left=0.06, right=0.98, bottom=bottom, top=top, wspace=0.3, hspace=hspace)
    for i, row in enumerate(rows):
        for j in range(ncol):
            if j < len(row):
                draw(fig, axes[i][j], row[j])
            else:
                axes[i][j].set_visible(False)
    return fig


def read_maps(folder, kind):
    """FOLDER/<kind>.json and the maps it lists (ValueError when it lists none)."""
    doc = results.read_json(os.path.join(folder, kind + ".json"))
    maps = doc.get("maps", [])
    if not maps:
        raise ValueError("%s.json lists no maps" % kind)
    return doc, maps


def plot_verify(folder, out_dir=None):
    """Draws the maps of the verify output in `folder` into out_dir (default: folder)."""
    out_dir = out_dir or folder
    doc, maps = read_maps(folder, "verify")
    tables = {m["name"]: results.read_table(os.path.join(folder, m["csv"])) for m in maps}
    fig = map_grid(maps, lambda f, ax, m: draw_map(ax, tables[m["name"]], m["pbar"], slice_title(m), f),
                   bottom=0.07, top=0.93, hspace=0.35)
    fig.suptitle("D maps of the trained policy (CSV: map_<axis>_<n>.csv)", fontsize=10)
    results.save_figure(fig, os.path.join(out_dir, "verify_all_maps.png"))
    plt.close(fig)
    # The paper's figure: the maps at the reference slice, one per axis.
    ref = doc.get("reference", {})

    def at_reference(m):
        return (abs(m["v_z_mps"] - ref.get("v_z_mps", m["v_z_mps"])) < 1e-9 and
                abs(m["omega_y_radps"] - ref.get("omega_y_radps", m["omega_y_radps"])) < 1e-9)

    panels = []
    for axis in ("x", "y"):
        cand = [m for m in maps if m["axis"] == axis and at_reference(m)] or \
               [m for m in maps if m["axis"] == axis]
        if cand:
            panels.append(cand[0])
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.4), squeeze=False)
    fig.subplots_adjust(left=0.07, right=0.97, bottom=0.12, top=0.86, wspace=0.25)
    for ax, m in zip(axes[0], panels):
        draw_map(ax, tables[m["name"]], m["pbar"], slice_title(m), fig)
    vf = doc.get("violation_fraction", {})
    fig.suptitle("Almost-Lyapunov check: violation fraction x %.3f %%, y %.3f %% (%s samples/axis)"
                 % (100 * vf.get("x", float("nan")), 100 * vf.get("y", float("nan")),
                    doc.get("samples", {}).get("x", "?")), fontsize=10)
    results.save_figure(fig, os.path.join(out_dir, "verify_maps.png"))
    plt.close(fig)


def plot_particle(folder, out_dir=None):
    """Draws the particle trajectories in `folder` into out_dir (default: folder)."""
    out_dir = out_dir or folder
    doc = results.read_json(os.path.join(folder, "particle.json"))
    maps = {(m["c_z_mode"], m["axis"]): m for m in doc.get("maps", [])}
    runs = doc.get("runs", [])
    fig, axes = plt.subplots(2, 2, figsize=(10.5, 8.6), squeeze=False)
    fig.subplots_adjust(left=0.07, right=0.97, bottom=0.07, top=0.92, wspace=0.25, hspace=0.3)
    colours = plt.get_cmap("tab10")
    for row, mode in enumerate(("true", "fixed")):
        for col, axis in enumerate(("x", "y")):
            ax = axes[row][col]
            pbar = "pbar_" + axis
            m = maps.get((mode, axis))
            if m is not None:
                feed = ("true $c_z$" if mode == "true"
                        else "$c_z \\equiv$ %g m" % doc.get("fixed_c_z_m", float("nan")))
                draw_map(ax, results.read_table(os.path.join(folder, m["csv"])), pbar,
                         "%s axis, policy fed %s" % (axis, feed), fig)
            for r in (r for r in runs if r["c_z_mode"] == mode):
                t = results.read_table(os.path.join(folder, r["csv"]))
                c = colours((r["index"] - 1) % 10)
                ax.plot(t[pbar], t["c_z_m"], color=c, lw=1.4, label="state %d" % r["index"])
                ax.plot(t[pbar][:1], t["c_z_m"][:1], "o", color=c, ms=4)
                ax.plot(t[pbar][-1:], t["c_z_m"][-1:], "x", color=c, ms=5)
            if row == 0 and col == 0:
                ax.legend(fontsize=7, loc="upper right")
    fig.suptitle("Simplified simulation (Eq. partcle_sim_model), $v_z$ = %g m/s: "
                 "trajectories over the D maps" % doc.get("v_z_mps", float("nan")), fontsize=10)
    results.save_figure(fig, os.path.join(out_dir, "particle_trajectories.png"))
    plt.close(fig)


CERTIFY_COLOURS = {"safe": "#8c7bc0", "undecided": "#f2b134", "violating": "#00a000", "excluded": "#c8c8c8"}


def read_rectangles(path, pbar_name):
    """A certify map CSV: {status: (N, 4) array of pbar_lo, pbar_hi, c_z_lo, c_z_hi}."""
    cols = [pbar_name + "_lo", pbar_name + "_hi", "c_z_m_lo", "c_z_m_hi"]
    out = {s: [] for s in CERTIFY_COLOURS}
    with open(path, "r", encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            if row["status"] not in out:
                raise ValueError("%s: unknown status %r" % (path, row["status"]))
            out[row["status"]].append([float(row[c]) for c in cols])
    return {s: np.array(v).reshape(-1, 4) for s, v in out.items()}


def draw_certify_map(ax, rects, pbar_name, title, entry):
    """The leaves of one slice as rectangles (pbar horizontal, c_z vertical)."""
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Patch
    for status in ("safe", "excluded", "undecided", "violating"):  # the worst drawn last
        r = rects[status]
        if not r.size:
            continue
        verts = np.stack([np.column_stack([r[:, 0], r[:, 2]]), np.column_stack([r[:, 1], r[:, 2]]),
                          np.column_stack([r[:, 1], r[:, 3]]), np.column_stack([r[:, 0], r[:, 3]])], axis=1)
        # Edges in the face colour keep boxes thinner than a pixel visible.
        ax.add_collection(PolyCollection(verts, facecolors=CERTIFY_COLOURS[status],
                                         edgecolors=CERTIFY_COLOURS[status], linewidths=0.3))
    ax.autoscale_view()
    ax.set_xlabel(AXIS_LABEL.get(pbar_name, pbar_name))
    ax.set_ylabel(r"$c_z$ (m)")
    ax.set_title(title, fontsize=9)
    ax.legend(handles=[Patch(color=CERTIFY_COLOURS[s], label="%s %.3f %%" % (s, 100 * entry.get(s + "_area_fraction", 0.0)))
                       for s in ("safe", "violating", "undecided")] + [Patch(color=CERTIFY_COLOURS["excluded"], label="excluded")],
              fontsize=7, loc="upper right", framealpha=0.85)


def plot_certify(folder, out_dir=None):
    """Draws the certificate's maps in `folder` into out_dir (default: folder)."""
    out_dir = out_dir or folder
    doc, maps = read_maps(folder, "certify")

    def panel(fig, ax, m):
        rects = read_rectangles(os.path.join(folder, m["csv"]), m["pbar"])
        draw_certify_map(ax, rects, m["pbar"], slice_title(m).replace(": D at", ": boxes at"), m)

    fig = map_grid(maps, panel, bottom=0.08, top=0.9, hspace=0.4)
    parts = []
    for axis, a in sorted(doc.get("axes", {}).items()):
        parts.append("%s safe %.3f %%, violating %.3f %%, undecided %.3f %%" % (
            axis, 100 * a["safe_fraction"], 100 * a["violating_fraction"], 100 * a["undecided_fraction"]))
    eps = next(iter(doc.get("axes", {}).values()), {}).get("epsilon", float("nan"))
    fig.suptitle("Certificate over the whole RoI outside |pbar| < %g: %s\n(slices of the boxes; CSV: certify_map_<axis>_<n>.csv)"
                 % (eps, "; ".join(parts)), fontsize=9)
    results.save_figure(fig, os.path.join(out_dir, "certify_maps.png"))
    plt.close(fig)


PLOTS = {"verify": plot_verify, "particle": plot_particle, "certify": plot_certify}


def main(argv):
    if len(argv) != 3 or argv[1] not in PLOTS:
        sys.stderr.write("usage: python3 -m isim_reports.method_maps verify|particle|certify DIR\n")
        return 2
    folder = argv[2]
    try:
        PLOTS[argv[1]](folder)
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write("isim_reports.method_maps: %s: %s\n" % (folder, e))
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
