"""Per-run figures of the report, from one policy trace (DIR/traces/run_NNNNN.csv).

  velocity    -- commanded vs actual velocity on the gimbal axes and yaw rate (the paper's
                 Fig. realflightcmdrespond, upper panels)
  image       -- bounding-box area and p̄_x, p̄_y vs time (its lower panels)
  trajectory  -- top (N-E) and side (along-track vs altitude) views coloured by speed (Fig. position)
"""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

from isim_reports import results  # noqa: E402

DPI = 110
CMD, ACT = "#d1495b", "#1f4e9c"


def run_title(label, rec):
    miss = rec["miss_distance_m"]
    return "run %d (%s): miss distance %s (%s), termination %s" % (
        rec["run"], label, ("%.3g m" % miss) if math.isfinite(miss) else "n/a",
        "hit" if rec["hit"] else "no hit", rec["termination"] or "?")


def _mark_closest(ax, rec):
    t = rec.get("time_to_closest_s", math.nan)
    if math.isfinite(t):
        ax.axvline(t, color="grey", ls=":", lw=1)


def _save(fig, path):
    results.save_figure(fig, path, dpi=DPI)
    plt.close(fig)
    return True


def velocity(trace, label, rec, path):
    """Four panels: v_x, v_y, v_z (gimbal frame) and yaw rate, command dashed, response solid."""
    if trace is None or trace["t_s"].size < 2:
        return False
    t = trace["t_s"]
    fig, axes = plt.subplots(4, 1, figsize=(6.6, 7.4), sharex=True)
    rows = (("v_x_mps", "cmd_v_x_mps", "$v_x$ (right) (m/s)"),
            ("v_y_mps", "cmd_v_y_mps", "$v_y$ (down) (m/s)"),
            ("v_z_mps", "cmd_v_z_mps", "$v_z$ (forward) (m/s)"),
            ("yaw_rate_radps", "cmd_yaw_rate_radps", r"$\omega_y$ yaw rate (rad/s)"))
    for ax, (act, cmd, name) in zip(axes, rows):
        ax.plot(t, trace[cmd], color=CMD, ls="--", lw=1.2, label="commanded")
        ax.plot(t, trace[act], color=ACT, lw=1.2, label="actual")
        _mark_closest(ax, rec)
        ax.set_ylabel(name, fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("time (s)  (dotted: closest approach)")
    fig.suptitle("Commanded vs actual velocity (gimbal frame)\n" + run_title(label, rec), fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def _shade_lost(ax, t, valid):
    """Grey bands where the policy had no valid target."""
    lost = valid < 0.5
    if not lost.any():
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[0], lost.astype(int), [0]])))
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    for a, b in zip(edges[::2], edges[1::2]):
        ax.axvspan(t[a] - dt / 2, t[b - 1] + dt / 2, color="#bbbbbb", alpha=0.4, lw=0)


def image(trace, label, rec, path):
    """Bounding-box area (px^2) and p̄ vs time; samples without a target masked and shaded."""
    if trace is None or trace["t_s"].size < 2:
        return False
    t, valid = trace["t_s"], trace["target_valid"]
    area = np.where(valid > 0.5, trace["box_w_px"] * trace["box_h_px"], np.nan)
    fig, axes = plt.subplots(2, 1, figsize=(6.6, 5.4), sharex=True)
    axes[0].plot(t, area, color="#6a3d9a", lw=1.3, label="box area")
    pos = area[np.isfinite(area) & (area > 0)]
    if pos.size and pos.max() > 20 * pos.min():
        axes[0].set_yscale("log")
    axes[0].set_ylabel("bounding-box area (px$^2$)")
    for key, name, colour in (("p_bar_x", r"$\bar p_x$", ACT), ("p_bar_y", r"$\bar p_y$", CMD)):
        axes[1].plot(t, np.where(valid > 0.5, trace[key], np.nan), color=colour, lw=1.3, label=name)
    axes[1].axhline(0, color="black", lw=0.6)
    axes[1].set_ylabel(r"$\bar p$ (normalised image coord.)")
    axes[1].set_xlabel("time (s)  (grey: no valid target, dotted: closest approach)")
    for ax in axes:
        _shade_lost(ax, t, valid)
        _mark_closest(ax, rec)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    fig.suptitle("Detection: bounding box and image error\n" + run_title(label, rec), fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def _coloured(ax, x, y, speed, norm):
    pts = np.column_stack([x, y])
    seg = np.stack([pts[:-1], pts[1:]], axis=1)
    lc = LineCollection(seg, cmap="viridis", norm=norm, lw=2.2)
    lc.set_array(0.5 * (speed[:-1] + speed[1:]))
    ax.add_collection(lc)
    ax.plot(x[:1], y[:1], "o", color="black", ms=5, label="start of the trace")
    return lc


def trajectory(trace, label, rec, path):
    """Top view (east right, north up) and side view (distance along the start-to-target line
    vs altitude), coloured by speed; the target at closest approach marked with a star."""
    if trace is None or trace["t_s"].size < 2:
        return False
    tr = trace
    t = tr["t_s"]
    tc = rec.get("time_to_closest_s", math.nan)
    k = int(np.argmin(np.abs(t - tc))) if math.isfinite(tc) else t.size - 1
    n, e, up = tr["p_n_m"], tr["p_e_m"], -tr["p_d_m"]
    tn, te, tup = tr["target_n_m"], tr["target_e_m"], -tr["target_d_m"]
    speed = tr["speed_mps"]
    norm = Normalize(float(np.nanmin(speed)), max(float(np.nanmax(speed)), float(np.nanmin(speed)) + 1e-6))
    fig, axes = plt.subplots(1, 2, figsize=(11.5, 5.2), layout="constrained",
                             gridspec_kw={"width_ratios": [1, 1.5]})
    moving = np.ptp(tn) + np.ptp(te) + np.ptp(tup) > 1e-6

    def target_and_axes(ax, tx, ty, xlabel, ylabel, title):
        """The target (path if it moves, position at closest approach) and the view's labels."""
        if moving:
            ax.plot(tx, ty, color="#d1495b", ls="--", lw=1, label="target path")
        ax.plot(tx[k], ty[k], "*", color="#d1495b", ms=14, label="target at closest approach")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=9)
        ax.autoscale_view()
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")

    ax = axes[0]
    lc = _coloured(ax, e, n, speed, norm)
    ax.set_aspect("equal", adjustable="datalim")
    target_and_axes(ax, te, tn, "east (m)", "north (m)", "Top view")
    # Side view: horizontal distance along the line from the first position to the target.
    d = np.array([tn[k] - n[0], te[k] - e[0]])
    u = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-9 else np.array([1.0, 0.0])
    along = (n - n[0]) * u[0] + (e - e[0]) * u[1]
    t_along = (tn - n[0]) * u[0] + (te - e[0]) * u[1]
    _coloured(axes[1], along, up, speed, norm)
    target_and_axes(axes[1], t_along, tup, "distance along the start-to-target line (m)", "altitude, up (m)",
                    "Side view (axes not to scale)")
    fig.colorbar(lc, ax=list(axes), label="speed (m/s)", shrink=0.9)
    fig.suptitle("Trajectory: " + run_title(label, rec), fontsize=9)
    return _save(fig, path)
